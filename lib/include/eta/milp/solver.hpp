// eta's MILP solver: a bounded-variable primal/dual simplex on a sparse LU factorization of the
// basis with product-form updates, inside a branch and bound with a fixed node pool (no
// recursion, no heap).
//
//   static eta::milp::Problem<float, 64, 128, 768> problem;          // the caller owns all memory
//   static eta::milp::Workspace<float, 64, 128, 768, 200> workspace; // rows, cols, nonzeros, nodes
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
  NumericalFeasible,          ///< the search ended with nodes lost to numerical trouble; incumbent valid, not proven
  CapacityExceeded,           ///< the problem is larger than the workspace, or the builder overflowed
  InvalidInput,               ///< NaN/inf data, inconsistent bounds, malformed problem
  kCount                      ///< number of statuses (sentinel)
};

const char* to_string(MilpStatus s) noexcept;

/// True when the status guarantees Result::x holds a feasible incumbent.
constexpr bool has_solution(MilpStatus s) noexcept {
  return s == MilpStatus::Optimal || s == MilpStatus::GapLimit ||
         s == MilpStatus::NodeLimitFeasible || s == MilpStatus::IterationLimitFeasible ||
         s == MilpStatus::TimeLimitFeasible || s == MilpStatus::NumericalFeasible;
}

/// Monotonic clock for the optional wall-clock limit [us]; ctx is passed back unchanged.
using ClockFn = std::uint64_t (*)(void* ctx);
/// A primal heuristic: from a node's LP solution (columns first, ncols values) propose an
/// integer-feasible point, or return nullptr. The solver checks what it returns.
template <typename T>
using HeuristicFn = const T* (*)(void* ctx, const T* lp_x);

/// The opt-in search stages: root probing, node propagation, the feasibility pump and
/// reliability branching (lib/src/milp/search.hpp). A program links their code only when it
/// names extended_search<T>() (as Settings::extensions); the planner does not.
template <typename T>
struct SearchExtensions;
template <typename T>
const SearchExtensions<T>* extended_search() noexcept;

/// How solve() searches. Limits first, then tolerances, then the search's stages. Defaults suit
/// a general MILP; docs/solver.md ("Solver numbers") gives what each stage measured on MIPLIB 3 and the planner.
template <typename T>
struct Settings {
  // Limits: whichever is reached first stops the search with an ...Feasible / ...NoIncumbent status.
  std::uint32_t max_nodes = 100000;        ///< B&B nodes whose LP is solved, root included (>= 1)
  std::uint32_t max_iterations = 2000000;  ///< simplex pivots and bound flips in total, every LP of the solve
  ClockFn clock = nullptr;                 ///< optional monotonic clock for time_limit_us
  void* clock_ctx = nullptr;               ///< passed to clock
  std::uint64_t time_limit_us = 0;         ///< 0: none [us]; checked before each node LP
  T abs_gap = 0;                           ///< stop when incumbent - bound <= abs_gap (objective units)
  T rel_gap = 0;                           ///< stop when gap <= rel_gap * max(1, |incumbent|)

  // Tolerances (absolute unless stated).
  T int_tol = sizeof(T) >= 8 ? T(1e-6) : T(1e-4);    ///< |x - round(x)| below this is integral (< 0.5)
  T primal_tol = sizeof(T) >= 8 ? T(1e-7) : T(2e-5); ///< bound / row violation allowed
  T dual_tol = sizeof(T) >= 8 ? T(1e-7) : T(2e-5);   ///< reduced-cost sign tolerance
  T pivot_tol = sizeof(T) >= 8 ? T(1e-7) : T(1e-5);  ///< smallest |pivot| accepted (relative)
  T opt_tol = sizeof(T) >= 8 ? T(1e-9) : T(1e-5);    ///< relative gap counted as proven optimal
  std::uint16_t refactor_period = 50;      ///< basis updates between re-inversions (>= 1)

  // The caller's start and heuristic (both are checked before they are accepted).
  const T* initial_solution = nullptr;     ///< optional start incumbent (ncols values), e.g. last plan
  HeuristicFn<T> heuristic = nullptr;      ///< optional problem-specific heuristic (root, then every period)
  void* heuristic_ctx = nullptr;
  std::uint32_t heuristic_period = 10;     ///< nodes between heuristic calls (>= 1)

  // Node heuristics (always linked).
  bool use_rounding_heuristic = true;      ///< try rounding the LP solution at each node
  /// Diving at the root, then every dive_period nodes (0: never): from a node's LP optimum, one
  /// fractional integer column fixed per LP (by turns: fewest locks, towards the incumbent,
  /// nearest integer), one backtrack per step, until the LP is integral or worse than the
  /// incumbent. Dive LPs are not nodes; their pivots count in max_iterations.
  std::uint32_t dive_period = 0;
  /// After each incumbent found, per integer column whose move by one improves the objective: that
  /// column moved, the other integer columns fixed at the incumbent except those sharing a row
  /// with it, one LP (then a dive) over the rest.
  bool improve_incumbent = false;
  /// Pivots the dives and the improvement may take together, in percent of the tree's pivots
  /// so far (the root's included, plus 50).
  std::uint32_t heuristic_pivot_percent = 100;

  // The opt-in stages: any of them on needs extensions = extended_search<T>(), else solve()
  // returns invalid_input.
  const SearchExtensions<T>* extensions = nullptr;
  /// Root probing rounds (0: off): each binary fixed at 0 and at 1, the bounds propagated; a
  /// side that fails fixes the column, bounds both sides imply tighten, and implications the
  /// root LP point violates become rows of the caller's problem (while its and the workspace's
  /// capacities allow), removed again before solve() returns; then the root LP is re-solved.
  std::uint32_t probing_rounds = 0;
  /// Before each node LP but the root's: the node's bounds propagated over the rows (a few
  /// passes); an unsatisfiable row prunes the node, implied integer bounds go to its LP.
  bool node_propagation = false;
  /// Feasibility pump rounds at the root while there is no incumbent (0: off); its pivots count
  /// in max_iterations (not in heuristic_pivot_percent).
  std::uint32_t pump_rounds = 0;
  /// Reliability branching: a fractional column with fewer than `reliability` pseudocost
  /// observations in a direction is scored by strong branching (both children's LPs, at most
  /// strong_pivots pivots each, 0: twice a node LP's mean, at least 10), at most
  /// strong_candidates (<= 16) columns per node by estimate, until strong_lookahead in a row do
  /// not beat the best. 0: pseudocost branching only (most-fractional until pseudocosts exist).
  std::uint8_t reliability = 0;
  std::uint8_t strong_candidates = 8;
  std::uint8_t strong_lookahead = 4;
  std::uint16_t strong_pivots = 0;
};

/// The search of `from` in another scalar: its limits, gaps and stages, with To's default
/// tolerances; the caller's start, heuristic and stages table (typed by scalar) are not carried
/// over: extensions is extended_search<To>() where from named one.
template <typename To, typename From>
Settings<To> same_search(const Settings<From>& from) noexcept {
  Settings<To> to;
  to.max_nodes = from.max_nodes;
  to.max_iterations = from.max_iterations;
  to.clock = from.clock;
  to.clock_ctx = from.clock_ctx;
  to.time_limit_us = from.time_limit_us;
  to.abs_gap = static_cast<To>(from.abs_gap);
  to.rel_gap = static_cast<To>(from.rel_gap);
  to.use_rounding_heuristic = from.use_rounding_heuristic;
  to.dive_period = from.dive_period;
  to.improve_incumbent = from.improve_incumbent;
  to.heuristic_pivot_percent = from.heuristic_pivot_percent;
  to.extensions = from.extensions != nullptr ? extended_search<To>() : nullptr;
  to.probing_rounds = from.probing_rounds;
  to.node_propagation = from.node_propagation;
  to.pump_rounds = from.pump_rounds;
  to.reliability = from.reliability;
  to.strong_candidates = from.strong_candidates;
  to.strong_lookahead = from.strong_lookahead;
  to.strong_pivots = from.strong_pivots;
  return to;
}

template <typename T>
struct Result {
  MilpStatus status = MilpStatus::InvalidInput;
  T objective = 0;             ///< incumbent objective, problem sense, offset included (NaN if none)
  T best_bound = 0;            ///< proven bound on the optimum (same sense)
  T gap = 0;                   ///< |objective - best_bound| (inf without incumbent)
  std::uint32_t nodes = 0;     ///< B&B nodes solved
  std::uint32_t iterations = 0;  ///< simplex pivots + bound flips
  std::uint32_t refactorizations = 0;      ///< basis factorizations, all causes
  std::uint32_t forced_refactorizations = 0;  ///< of those, forced by a failed stability check
  std::uint32_t factor_nnz_max = 0;        ///< peak use of the factor pool (LU + updates) [entries]
  std::uint32_t max_open_nodes = 0;  ///< peak node pool use
  std::uint32_t incumbent_updates = 0;
  std::uint32_t dives = 0;           ///< dives started
  std::uint32_t dive_lps = 0;        ///< LPs solved inside dives (not counted in nodes)
  std::uint32_t dive_incumbents = 0; ///< incumbents the dives found
  std::uint32_t improvement_lps = 0;  ///< LPs of the incumbent improvement (not counted in nodes)
  std::uint32_t improvements = 0;     ///< incumbents it found
  std::uint32_t cuts = 0;             ///< implication rows probing added at the root
  std::uint32_t probing_fixed = 0;    ///< binaries fixed and integer bounds tightened by probing
  std::uint32_t propagation_pruned = 0;  ///< nodes node_propagation found infeasible before their LP
  std::uint32_t pump_lps = 0;         ///< feasibility-pump LPs (not counted in nodes)
  std::uint32_t pump_incumbents = 0;  ///< incumbents the pump found
  std::uint32_t strong_lps = 0;       ///< strong-branching trial LPs (not counted in nodes)
  std::uint32_t strong_closed = 0;    ///< of those, children found infeasible or cut off
  const T* x = nullptr;        ///< incumbent, ncols values, in the workspace (valid until reuse)
  bool has_incumbent() const noexcept { return x != nullptr; }
};

enum class NodeState : std::uint8_t { Free, Open, Branched };

/// One branch-and-bound node: the bound change that created it, linked to its parent.
template <typename T>
struct Node {
  T bound;                 ///< LP bound of the parent (a lower bound of this subtree, minimising)
  T frac;                  ///< distance the branching moved the variable (for pseudocosts)
  std::int32_t parent;     ///< pool index of the parent, -1 for the root
  Index var;               ///< branched column (kNoIndex for the root)
  std::uint16_t depth;
  std::uint16_t live_children;
  NodeState state;         ///< in the pool: free, open (waiting for its LP) or branched
  std::uint8_t up;         ///< 1: var >= value; 0: var <= value
  T value;                 ///< the bound the branching sets
};

/// Position in the factor pool.
using FactorIndex = std::uint16_t;
inline constexpr std::size_t kMaxFactorNnz = 0xFFFF;
/// pos_info: set for a position in the kernel of the factorized basis (then the low bits: its step).
inline constexpr Index kKernelBit = 0x8000;
/// Pointers into a Workspace's storage: what the solver works on, free of capacities.
template <typename T>
struct WorkspaceView {
  Index max_rows = 0, max_cols = 0;
  std::uint32_t max_nnz = 0;         ///< nonzeros of A the column copy holds
  std::uint32_t max_factor_nnz = 0;  ///< entries of the factor pool (LU of the basis + updates)
  std::uint32_t max_nodes = 0;
  // Variables 0..n-1 are columns, n..n+m-1 are row activities r = A x ("logicals").
  T* lb = nullptr;                     // [C+R] working bounds
  T* ub = nullptr;                     // [C+R]
  T* lb_save = nullptr;                // [C] true bounds while the primal simplex runs on perturbed ones
  T* ub_save = nullptr;                // [C]
  T* x = nullptr;                      // [C+R] values
  T* d = nullptr;                      // [C+R] reduced costs
  T* c = nullptr;                      // [C] internal (minimising) costs (logicals: 0)
  std::uint8_t* var_state = nullptr;   // [C+R]
  Index* head = nullptr;               // [R] basic variable of each basis position
  Index* pos = nullptr;                // [C] basis position of each basic column, kNoIndex if nonbasic
  T* work_col = nullptr;               // [R]
  T* work_y = nullptr;                 // [R]
  T* alpha_row = nullptr;              // [C] pivot row, columns (logicals: -work_y)
  T* root_lb = nullptr;                // [C] bounds valid for the whole tree (tightened by reduced costs)
  T* root_ub = nullptr;                // [C]
  T* root_d = nullptr;                 // [C] reduced costs of the root LP
  T* incumbent = nullptr;              // [C]
  T* trial = nullptr;                  // [C]
  T* pc_sum = nullptr;                 // [2C] pseudocost sums (down, up)
  std::uint8_t* pc_count = nullptr;    // [2C] observations per pseudocost (saturates at 255)
  Node<T>* nodes = nullptr;            // [Nodes]
  // A by columns (indexed once per solve): the row and the Problem's entry of each nonzero.
  std::uint32_t* col_start = nullptr;  // [C+1]
  Index* col_row = nullptr;            // [NZ]
  Index* col_entry = nullptr;          // [NZ]
  // The basis factorization (see lib/src/milp/basis_factor.hpp).
  Index* row_pos = nullptr;            // [R] basis position of row i's logical, kNoIndex if nonbasic
  Index* row_step = nullptr;           // [R] LU step that pivoted kernel row i
  Index* step_row = nullptr;           // [R] pivot row of each LU step
  Index* step_pos = nullptr;           // [R] basis position of each LU step's column
  Index* step_col = nullptr;           // [R] that column (as it was when factorized)
  Index* row_count = nullptr;          // [R] scratch: nonzeros per kernel row (Markowitz) during a
                                       //   factorization; the rows of btran_unit's nonzeros after one
  Index* pos_info = nullptr;           // [R] per basis position of the factorized basis: the row of
                                       //   its logical, or kKernelBit | its LU step
  Index* pattern = nullptr;            // [C+R] scratch: rows of a column being factored (LU), and the
                                       //   pivot row's nonzero variables during a dual iteration
  Index* col_step = nullptr;           // [C] LU step of each kernel column, kNoIndex for the others
  std::uint8_t* mark = nullptr;        // [R] scratch: row in pattern
  FactorIndex* step_begin = nullptr;   // [2R+1] step t: U entries [2t, 2t+1), L entries [2t+1, 2t+2)
  T* step_diag = nullptr;              // [R] U's diagonal per step
  T* fwork = nullptr;                  // [R] scratch of the solves, by row
  T* bwork = nullptr;                  // [R] scratch of the solves, by position
  Index* eta_pos = nullptr;            // [E] basis position each product-form update replaced
  T* eta_pivot = nullptr;              // [E] its pivot element
  FactorIndex* eta_begin = nullptr;    // [E+1] its entries in the pool
  Index* pool_index = nullptr;         // [F] factor pool: row, step or position of each entry
  T* pool_value = nullptr;             // [F]
};

/// Product-form updates kept between factorizations (each also needs room in the factor pool).
inline constexpr std::size_t kMaxBasisUpdates = 64;
/// Default factor pool: the LU of the basis and the updates after it, in entries.
constexpr std::size_t default_factor_nnz(std::size_t rows, std::size_t nnz) noexcept {
  return nnz / 2 + rows > kMaxFactorNnz ? kMaxFactorNnz : nnz / 2 + rows;
}

/// All solver memory for problems up to R rows, C columns and NZ nonzeros, with a pool of Nodes
/// branch-and-bound nodes and a factor pool of F entries (the basis LU and its updates: when the
/// updates fill it the basis is re-factorized; a factorization that does not fit is reported as
/// capacity_exceeded). Static storage is the intended home (it is large).
template <typename T, std::size_t R, std::size_t C, std::size_t NZ, std::size_t Nodes,
          std::size_t F = default_factor_nnz(R, NZ)>
class Workspace {
  static_assert(R >= 1 && C >= 1 && R + C < kNoIndex && R < kKernelBit, "16-bit indices");
  static_assert(NZ >= 1 && NZ <= kNoIndex, "the column copy indexes nonzeros in 16 bits");
  static_assert(F >= R && F <= kMaxFactorNnz, "factor pool: 16-bit entry indices");
  static_assert(Nodes >= 2 && Nodes < 0x7FFFFFFF, "node pool size");
  static constexpr std::size_t E = kMaxBasisUpdates;

 public:
  constexpr Workspace() noexcept = default;
  constexpr WorkspaceView<T> view() noexcept {
    WorkspaceView<T> v{};
    v.max_rows = static_cast<Index>(R);
    v.max_cols = static_cast<Index>(C);
    v.max_nnz = static_cast<std::uint32_t>(NZ);
    v.max_factor_nnz = static_cast<std::uint32_t>(F);
    v.max_nodes = static_cast<std::uint32_t>(Nodes);
    v.lb = lb_;
    v.ub = ub_;
    v.lb_save = lb_save_;
    v.ub_save = ub_save_;
    v.x = x_;
    v.d = d_;
    v.c = c_;
    v.var_state = var_state_;
    v.head = head_;
    v.pos = pos_;
    v.work_col = work_col_;
    v.work_y = work_y_;
    v.alpha_row = alpha_row_;
    v.root_lb = root_lb_;
    v.root_ub = root_ub_;
    v.root_d = root_d_;
    v.incumbent = incumbent_;
    v.trial = trial_;
    v.pc_sum = pc_sum_;
    v.pc_count = pc_count_;
    v.nodes = nodes_;
    v.col_start = col_start_;
    v.col_row = col_row_;
    v.col_entry = col_entry_;
    v.row_pos = row_pos_;
    v.row_step = row_step_;
    v.step_row = step_row_;
    v.step_pos = step_pos_;
    v.step_col = step_col_;
    v.row_count = row_count_;
    v.pos_info = pos_info_;
    v.pattern = pattern_;
    v.col_step = col_step_;
    v.mark = mark_;
    v.step_begin = step_begin_;
    v.step_diag = step_diag_;
    v.fwork = fwork_;
    v.bwork = bwork_;
    v.eta_pos = eta_pos_;
    v.eta_pivot = eta_pivot_;
    v.eta_begin = eta_begin_;
    v.pool_index = pool_index_;
    v.pool_value = pool_value_;
    return v;
  }

 private:
  T lb_[C + R]{};
  T ub_[C + R]{};
  T lb_save_[C]{};
  T ub_save_[C]{};
  T x_[C + R]{};
  T d_[C + R]{};
  T c_[C]{};
  T alpha_row_[C]{};
  T work_col_[R]{};
  T work_y_[R]{};
  T root_lb_[C]{};
  T root_ub_[C]{};
  T root_d_[C]{};
  T incumbent_[C]{};
  T trial_[C]{};
  T pc_sum_[2 * C]{};
  Node<T> nodes_[Nodes]{};
  std::uint32_t col_start_[C + 1]{};
  T step_diag_[R]{};
  T fwork_[R]{};
  T bwork_[R]{};
  T eta_pivot_[E]{};
  FactorIndex step_begin_[2 * R + 1]{};
  FactorIndex eta_begin_[E + 1]{};
  T pool_value_[F]{};
  Index head_[R]{};
  Index pos_[C]{};
  Index col_row_[NZ]{};
  Index col_entry_[NZ]{};
  Index row_pos_[R]{};
  Index row_step_[R]{};
  Index step_row_[R]{};
  Index step_pos_[R]{};
  Index step_col_[R]{};
  Index row_count_[R]{};
  Index pos_info_[R]{};
  Index pattern_[C + R]{};
  Index col_step_[C]{};
  Index eta_pos_[E]{};
  Index pool_index_[F]{};
  std::uint8_t var_state_[C + R]{};
  std::uint8_t pc_count_[2 * C]{};
  std::uint8_t mark_[R]{};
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
