// eta's MILP solver: a bounded-variable primal/dual simplex on an explicit dense basis inverse,
// inside a branch and bound with a fixed node pool (no recursion, no heap).
//
//   static eta::milp::Problem<float, 64, 128, 768> problem;          // the caller owns all memory
//   static eta::milp::Workspace<float, 64, 128, 200> workspace;
//   ... build problem.view() ...
//   eta::milp::Result<float> r = eta::milp::solve(problem.view(), workspace.view(), settings);
//   if (r.has_incumbent()) use(r.x);   // also after a node, iteration or time limit
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/milp/model.hpp"

namespace eta::milp {

/// Why the solver stopped. "...Feasible" limit statuses carry an incumbent the caller may act on.
enum class MilpStatus : std::uint8_t {
  Optimal = 0,                ///< proven optimal (within the optimality tolerance)
  GapLimit,                   ///< stopped with gap <= Settings::abs_gap or rel_gap; incumbent valid
  NodeLimitFeasible,          ///< max_nodes or the node pool reached; incumbent valid
  NodeLimitNoIncumbent,       ///< max_nodes or the node pool reached before any incumbent
  IterationLimitFeasible,     ///< max_iterations (simplex pivots) reached; incumbent valid
  IterationLimitNoIncumbent,  ///< max_iterations reached before any incumbent
  TimeLimitFeasible,          ///< the clock passed time_limit_us; incumbent valid
  TimeLimitNoIncumbent,       ///< the clock passed time_limit_us before any incumbent
  Infeasible,                 ///< no integer-feasible point exists
  Unbounded,                  ///< the LP relaxation is unbounded
  Numerical,                  ///< numerical trouble (singular basis that could not be repaired, stalls)
  CapacityExceeded,           ///< the problem is larger than the workspace, or the builder overflowed
  InvalidInput,               ///< NaN/inf data, inconsistent bounds, malformed problem
  kCount                      ///< number of statuses (sentinel)
};

const char* to_string(MilpStatus s) noexcept;

/// True when the status guarantees Result::x holds a feasible incumbent.
constexpr bool has_solution(MilpStatus s) noexcept {
  return s == MilpStatus::Optimal || s == MilpStatus::GapLimit ||
         s == MilpStatus::NodeLimitFeasible || s == MilpStatus::IterationLimitFeasible ||
         s == MilpStatus::TimeLimitFeasible;
}

/// Monotonic clock for the optional wall-clock limit [us]; ctx is passed back unchanged.
using ClockFn = std::uint64_t (*)(void* ctx);
/// A primal heuristic: from a node's LP solution (columns first, ncols values) propose an
/// integer-feasible point, or return nullptr. The solver checks what it returns.
template <typename T>
using HeuristicFn = const T* (*)(void* ctx, const T* lp_x);

template <typename T>
struct Settings {
  std::uint32_t max_nodes = 100000;        ///< B&B nodes whose LP is solved, root included
  std::uint32_t max_iterations = 2000000;  ///< simplex pivots and bound flips in total
  T abs_gap = 0;                           ///< stop when incumbent - bound <= abs_gap (objective units)
  T rel_gap = 0;                           ///< stop when gap <= rel_gap * max(1, |incumbent|)
  T int_tol = sizeof(T) >= 8 ? T(1e-6) : T(1e-4);    ///< |x - round(x)| below this is integral
  T primal_tol = sizeof(T) >= 8 ? T(1e-7) : T(2e-5); ///< bound / row violation allowed (absolute)
  T dual_tol = sizeof(T) >= 8 ? T(1e-7) : T(2e-5);   ///< reduced-cost sign tolerance
  T pivot_tol = sizeof(T) >= 8 ? T(1e-7) : T(1e-5);  ///< smallest |pivot| accepted (relative)
  T opt_tol = sizeof(T) >= 8 ? T(1e-9) : T(1e-5);    ///< relative gap counted as proven optimal
  std::uint16_t refactor_period = 50;      ///< basis updates between re-inversions
  bool use_rounding_heuristic = true;      ///< try rounding the LP solution at each node
  ClockFn clock = nullptr;                 ///< optional clock for time_limit_us
  void* clock_ctx = nullptr;               ///< passed to clock
  std::uint64_t time_limit_us = 0;         ///< 0: none [us]; checked before each node LP
  const T* initial_solution = nullptr;     ///< optional start incumbent (ncols values), e.g. last plan
  HeuristicFn<T> heuristic = nullptr;      ///< optional problem-specific heuristic (root, then every period)
  void* heuristic_ctx = nullptr;
  std::uint32_t heuristic_period = 10;     ///< nodes between heuristic calls (>= 1)
};

template <typename T>
struct Result {
  MilpStatus status = MilpStatus::InvalidInput;
  T objective = 0;             ///< incumbent objective, problem sense, offset included (NaN if none)
  T best_bound = 0;            ///< proven bound on the optimum (same sense)
  T gap = 0;                   ///< |objective - best_bound| (inf without incumbent)
  std::uint32_t nodes = 0;     ///< B&B nodes solved
  std::uint32_t iterations = 0;  ///< simplex pivots + bound flips
  std::uint32_t refactorizations = 0;
  std::uint32_t max_open_nodes = 0;  ///< peak node pool use
  std::uint32_t incumbent_updates = 0;
  const T* x = nullptr;        ///< incumbent, ncols values, in the workspace (valid until reuse)
  bool has_incumbent() const noexcept { return x != nullptr; }
};

/// One branch-and-bound node: the bound change that created it, linked to its parent.
template <typename T>
struct Node {
  T bound;                 ///< LP bound of the parent (a lower bound of this subtree, minimising)
  T frac;                  ///< distance the branching moved the variable (for pseudocosts)
  std::int32_t parent;     ///< pool index of the parent, -1 for the root
  Index var;               ///< branched column (kNoIndex for the root)
  std::uint16_t depth;
  std::uint16_t live_children;
  std::uint8_t state;      ///< free / open / branched
  std::uint8_t up;         ///< 1: var >= value; 0: var <= value
  T value;                 ///< the bound the branching sets
};

/// Pointers into a Workspace's storage: what the solver works on, free of capacities.
template <typename T>
struct WorkspaceView {
  Index max_rows, max_cols;
  std::uint32_t max_nodes;
  // Variables 0..n-1 are columns, n..n+m-1 are row activities r = A x ("logicals").
  T* lb;                     // [C+R] working bounds
  T* ub;                     // [C+R]
  T* lb_save;                // [C+R] true bounds while the primal simplex runs on perturbed ones
  T* ub_save;                // [C+R]
  T* x;                      // [C+R] values
  T* d;                      // [C+R] reduced costs
  T* c;                      // [C+R] internal (minimising) costs
  std::uint8_t* var_state;   // [C+R]
  Index* head;               // [R] basic variable of each basis position
  Index* pos;                // [C] basis position of each basic column, kNoIndex if nonbasic
  Index* perm;               // [R] pivot rows of the last inversion
  Index* nz;                 // [R] scratch: positions of a dense vector's nonzeros
  T* binv;                   // [R*R] explicit basis inverse, row k = basis position k
  T* work_col;               // [R]
  T* work_y;                 // [R]
  T* alpha_row;              // [C+R]
  T* root_lb;                // [C] bounds valid for the whole tree (tightened by reduced costs)
  T* root_ub;                // [C]
  T* root_d;                 // [C] reduced costs of the root LP
  T* incumbent;              // [C]
  T* trial;                  // [C]
  T* pc_sum;                 // [2C] pseudocost sums (down, up)
  std::uint8_t* pc_count;    // [2C] observations per pseudocost (saturates at 255)
  Node<T>* nodes;            // [Nodes]
};

/// All solver memory for problems up to R rows and C columns (any number of nonzeros: A is read
/// from the Problem), with a pool of Nodes branch-and-bound nodes. Static storage is the
/// intended home (it is large).
template <typename T, std::size_t R, std::size_t C, std::size_t Nodes>
class Workspace {
  static_assert(R >= 1 && C >= 1 && R + C < kNoIndex, "16-bit indices");
  static_assert(Nodes >= 2 && Nodes < 0x7FFFFFFF, "node pool size");

 public:
  constexpr Workspace() noexcept = default;
  WorkspaceView<T> view() noexcept {
    return WorkspaceView<T>{static_cast<Index>(R), static_cast<Index>(C),
                            static_cast<std::uint32_t>(Nodes), lb_, ub_, lb_save_, ub_save_, x_, d_,
                            c_, var_state_, head_, pos_, perm_, nz_, binv_, work_col_, work_y_, alpha_row_,
                            root_lb_, root_ub_, root_d_, incumbent_, trial_, pc_sum_, pc_count_, nodes_};
  }

 private:
  T lb_[C + R]{};
  T ub_[C + R]{};
  T lb_save_[C + R]{};
  T ub_save_[C + R]{};
  T x_[C + R]{};
  T d_[C + R]{};
  T c_[C + R]{};
  std::uint8_t var_state_[C + R]{};
  Index head_[R]{};
  Index pos_[C]{};
  Index perm_[R]{};
  Index nz_[R]{};
  T binv_[R * R]{};
  T work_col_[R]{};
  T work_y_[R]{};
  T alpha_row_[C + R]{};
  T root_lb_[C]{};
  T root_ub_[C]{};
  T root_d_[C]{};
  T incumbent_[C]{};
  T trial_[C]{};
  T pc_sum_[2 * C]{};
  std::uint8_t pc_count_[2 * C]{};
  Node<T> nodes_[Nodes]{};
};

/// Solves p with the memory of ws. Never allocates, never recurses; on any input returns a
/// status (see MilpStatus), and the best incumbent found whatever the reason it stopped.
template <typename T>
Result<T> solve(const ProblemView<T>& p, const WorkspaceView<T>& ws, const Settings<T>& settings) noexcept;

extern template Result<float> solve(const ProblemView<float>&, const WorkspaceView<float>&,
                                    const Settings<float>&) noexcept;
extern template Result<double> solve(const ProblemView<double>&, const WorkspaceView<double>&,
                                     const Settings<double>&) noexcept;

}  // namespace eta::milp
