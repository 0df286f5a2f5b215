// The branch-and-bound search state, private to lib/src/milp. One object per solve() call, on
// the caller's stack; all arrays live in the caller's WorkspaceView.
//
// The stages live in their own files:
//   search.cpp            the driver: root, node loop, limits, statuses, the incumbent
//   tree.cpp              the node pool, node selection, bounds along a path, node LPs
//   branching.cpp         pseudocost branching (the fractional columns' scores)
//   node_heuristics.cpp   rounding, dives, incumbent improvement
// and the opt-in stages, linked only through extended_search<T>() (extended_search.cpp):
//   domain.cpp            bound propagation and root probing
//   pump.cpp              the feasibility pump
//   strong_branching.cpp  reliability (strong) branching
#pragma once
#include <cstdint>

#include "eta/detail/numeric.hpp"
#include "eta/milp/solver.hpp"
#include "lp_engine.hpp"

namespace eta::milp {
namespace detail {

using eta::detail::abs_of;
using eta::detail::finite;
using eta::detail::floor_of;
using eta::detail::max_of;

/// How a dive picks the next column to fix (see Settings::dive_period).
enum class DiveRule : std::uint8_t { Coefficient, Guided, Fractional };
/// Pivots added to the tree's when sharing them with the dives (small problems' roots take few).
constexpr std::uint64_t kDiveBasePivots = 50;
/// Upper bound of Settings::strong_candidates (the candidate list lives on the stack).
constexpr std::size_t kMaxStrongCandidates = 16;
/// Smallest gain a product score counts (a side that does not move the bound still scores).
constexpr double kMinGain = 1e-6;

/// A branching decision at a node: the column, its LP value, and its children's bounds
/// (the node's LP bound unless strong branching measured them) and which of them are open.
template <typename T>
struct Branch {
  Index var = kNoIndex;
  T value = T(0);
  T score = T(-1);
  T bound[2] = {T(0), T(0)};  ///< down, up
  bool open[2] = {true, true};
  bool measured = false;      ///< bounds from strong branching (the children skip the pseudocost update)
};

/// A column strong branching may score: its LP value and its estimated score.
template <typename T>
struct Candidate {
  Index var;
  T value;
  T estimate;
};

/// Feasibility of x (ncols values) for p, with tolerance tol scaled by each bound's magnitude.
template <typename T>
bool is_feasible(const ProblemView<T>& p, const T* x, T tol, T int_tol) noexcept;

template <typename T>
class FeasibilityPump;

template <typename T>
class BranchAndBound {
 public:
  /// @pre p fits ws and s is valid (solve() checks both). ext: the opt-in stages, or nullptr
  /// (then s asks for none of them).
  BranchAndBound(const ProblemView<T>& p, const WorkspaceView<T>& ws, const Settings<T>& s,
                 const SearchExtensions<T>* ext) noexcept
      : p_(p), problem_(p), w_(ws), s_(s), ext_(ext), n_(p.cols()), m_(p.rows()), base_rows_(p.rows()),
        lp_(p, ws, s, &res_) {}

  Result<T> run() noexcept;

  // The opt-in stages (extended_search.cpp lists them; SearchExtensions points at them).
  /// Probing and implication rows at the root (Settings::probing_rounds), appended to `problem`
  /// (the caller's storage: finish() removes them); re-solves the root LP after a round that
  /// changed anything. @return the root LP's status.
  [[gnu::noinline]] LpStatus probe(ProblemView<T>& problem) noexcept;
  /// propagate() from the node's bounds in w_.lb/ub, keeping only the integer columns' results
  /// (Settings::node_propagation). @return false when the node is infeasible.
  bool propagate_node() noexcept;
  /// Feasibility pump (Settings::pump_rounds) from the root's LP optimum; leaves the root LP
  /// re-solved with the true costs.
  [[gnu::noinline]] void pump() noexcept;
  /// Strong branching (see Settings::reliability) over the unreliable columns of the current LP
  /// point; may replace best. Not inlined: its candidate list is off the stack while the
  /// heuristics run.
  [[gnu::noinline]] void strong_branch(T z, Branch<T>* best) noexcept;

 private:
  friend class FeasibilityPump<T>;

  // Objective of the internal (minimising) problem <-> the caller's sense.
  T external(T z) const noexcept {
    return (p_.sense() == Sense::Maximize ? -z : z) + p_.objective_offset();
  }
  /// Column j's cost in the internal (minimising) problem.
  T internal_cost(Index j) const noexcept { return p_.sense() == Sense::Maximize ? -p_.cost(j) : p_.cost(j); }
  T internal_objective(const T* x) const noexcept {
    T z = T(0);
    for (Index j = 0; j < n_; ++j) z += w_.c[j] * x[j];
    return z;
  }
  /// Objective distance below the incumbent that a node must reach to be worth exploring
  /// (optimality tolerance; for an integral objective, anything less than 1 is no improvement).
  T proof_tol() const noexcept {
    const T scale = max_of(T(1), abs_of(incumbent_z_));
    const T tol = max_of(s_.opt_tol * scale, T(10) * s_.primal_tol);
    return integral_objective_ ? max_of(tol, T(1) - tol) : tol;
  }
  /// Cut-off for node LPs: a node whose bound reaches it cannot improve the incumbent enough.
  T cutoff() const noexcept {
    if (!has_incumbent_) return infinity<T>();
    const T scale = max_of(T(1), abs_of(incumbent_z_));
    return incumbent_z_ - max_of(proof_tol(), max_of(s_.abs_gap, s_.rel_gap * scale));
  }
  bool prunable(T bound) const noexcept { return has_incumbent_ && bound >= cutoff(); }
  /// True when a prunable bound was pruned by the caller's gap, not by the proof tolerance.
  bool user_gap_prune(T bound) const noexcept { return bound < incumbent_z_ - proof_tol(); }

  // The incumbent and the node heuristics (node_heuristics.cpp; try_incumbent in search.cpp).
  /// Rounds the integer columns of x and keeps it if feasible and better. @return feasible.
  bool try_incumbent(const T* x) noexcept;
  bool try_simple_rounding() noexcept;
  void count_locks(Index j, std::uint32_t* down, std::uint32_t* up) const noexcept;
  Index choose_dive(DiveRule rule, bool* up, bool* all_roundable) const noexcept;
  // The heuristics, probing and propagation are not inlined: their locals stay off the solver's
  // frame while the caller's heuristic (called from process_node) runs.
  [[gnu::noinline]] void dive(DiveRule rule) noexcept;
  [[gnu::noinline]] void improve() noexcept;
  /// The node heuristics on the LP point of the node just solved (rounding, the caller's
  /// heuristic, the pump, dives, improvement). @return they moved the LP and the working bounds.
  bool node_heuristics() noexcept;
  LpStatus heuristic_lp() noexcept {
    lp_.sync_nonbasic();
    const std::uint32_t before = res_.iterations;
    const LpStatus st = lp_.solve_dual(cutoff());
    heuristic_pivots_ += res_.iterations - before;
    return st;
  }
  bool heuristic_budget_left() const noexcept {
    const std::uint64_t tree = res_.iterations - heuristic_pivots_ - pump_pivots_;
    return std::uint64_t{heuristic_pivots_} * 100u < (tree + kDiveBasePivots) * s_.heuristic_pivot_percent;
  }

  // The opt-in stages, called through ext_ (set whenever s_ asks for them).
  bool call_propagate_node() noexcept { return (this->*ext_->propagate_node)(); }
  /// Bound propagation over every row from the column bounds in w_.lb/ub (a few passes).
  /// @return false when some row cannot be satisfied within them.
  [[gnu::noinline]] bool propagate() noexcept;
  /// Probes binary column z at 0 and at 1 from the root's bounds (one probing step): fixes it
  /// when one side is infeasible, tightens the integer bounds both sides imply, and adds the
  /// implication rows the LP point violates. @return false when both sides are infeasible.
  bool probe_column(ProblemView<T>& problem, Index z, Index round_first_row) noexcept;
  /// Appends the implication row sign_y * y + sign_x * x <= rhs unless it is there already.
  bool add_implication(ProblemView<T>& problem, Index y, T sign_y, Index x, T sign_x, T rhs,
                       Index round_first_row) noexcept;

  // The tree (tree.cpp).
  void tighten_from_root() noexcept;
  std::int32_t alloc_node() noexcept;
  void release(std::int32_t i) noexcept;
  /// Working column bounds of node i (the root's for i = -1): root bounds plus its path's changes.
  void apply_bounds(std::int32_t i) noexcept;
  LpStatus solve_node_lp() noexcept;
  std::int32_t select_open() noexcept;
  T best_open_bound() const noexcept;
  /// Makes `current` branched on br, with a child per open side. @return the child to plunge
  /// into, -1 when no side is open, -2 when the node pool is full.
  std::int32_t branch_on(std::int32_t current, const Branch<T>& br) noexcept;

  // Branching (branching.cpp).
  /// Scans the node's LP point: the best column by pseudocost among those reliable (all of
  /// them when reliability is off) into best (without one: the best estimate of the others,
  /// score -1); the others, best estimate first, into cand when it is given (else only
  /// counted, in *ncand). @return the number of fractional integer columns (0: integral).
  std::uint32_t scan_branching(T z, Branch<T>* best, Candidate<T>* cand, std::uint32_t* ncand) const noexcept;
  /// The pseudocost observation of a node's LP objective z against its parent's bound.
  void observe_pseudocost(const Node<T>& nd, T z) noexcept;
  bool lp_point_integral() const noexcept;

  // The driver (search.cpp).
  bool out_of_time() const noexcept {
    return s_.clock != nullptr && s_.time_limit_us != 0 &&
           s_.clock(s_.clock_ctx) - start_us_ >= s_.time_limit_us;
  }
  /// Why the search stops before the tree is exhausted (every limit of Settings and the pool).
  enum class Limit : std::uint8_t { Nodes, Pool, Time, Iterations };
  /// The one place a limit becomes a status: "...Feasible" with an incumbent, else "...NoIncumbent".
  MilpStatus stop_status(Limit why) const noexcept {
    switch (why) {
      case Limit::Nodes:
      case Limit::Pool: return has_incumbent_ ? MilpStatus::NodeLimitFeasible : MilpStatus::NodeLimitNoIncumbent;
      case Limit::Time: return has_incumbent_ ? MilpStatus::TimeLimitFeasible : MilpStatus::TimeLimitNoIncumbent;
      case Limit::Iterations: break;
    }
    return has_incumbent_ ? MilpStatus::IterationLimitFeasible : MilpStatus::IterationLimitNoIncumbent;
  }
  /// The limit that stops the search before the next node LP, if any (node count, clock).
  bool limit_before_node(Limit* why) const noexcept {
    if (res_.nodes >= s_.max_nodes) {
      *why = Limit::Nodes;
      return true;
    }
    if (out_of_time()) {
      *why = Limit::Time;
      return true;
    }
    return false;
  }
  /// Working bounds (columns with integers rounded inwards, then rows), internal costs, cleared
  /// pseudocosts and node pool. @return false when a column's bounds cross (infeasible).
  bool init_search() noexcept;
  /// The root LP: dual simplex from the slack basis, else the primal simplex.
  LpStatus solve_root() noexcept;
  /// The root LP, probing, the root's reduced costs. @return false (and *out, the result) when
  /// the search ends at the root.
  bool root(Result<T>* out) noexcept;
  /// The node `current` whose LP ended with st: pseudocosts, then prune, or record an integral
  /// point, or branch (heuristics, dives, improvement on the way). @return the child to plunge
  /// into, -1 to select from the open nodes, or -2 when the node pool is full.
  std::int32_t process_node(std::int32_t current, LpStatus st) noexcept;
  /// With an incumbent: true (and the status) when the gap to the best open bound is closed.
  bool gap_closed(MilpStatus* st, T* bound) const noexcept;
  Result<T> finish(MilpStatus st, T bound) noexcept;

  const ProblemView<T>& p_;
  /// The caller's problem as a handle on its storage: the rows probing appends go through it,
  /// and finish() truncates them again.
  ProblemView<T> problem_;
  WorkspaceView<T> w_;
  const Settings<T>& s_;
  const SearchExtensions<T>* ext_;
  Index n_;
  Index m_;
  Index base_rows_;  ///< the caller's rows (the probing rows after them are removed at the end)
  Result<T> res_{};
  LpEngine<T> lp_;
  bool has_incumbent_ = false;
  bool integral_objective_ = false;
  bool gap_pruned_ = false;
  bool root_solved_ = false;
  bool lost_nodes_ = false;  ///< a node was dropped for numerical reasons: no optimality proof
  T incumbent_z_ = T(0);
  T root_z_ = T(0);
  std::int32_t free_head_ = -1;
  std::uint32_t open_ = 0;
  std::uint32_t used_ = 0;  ///< pool slots ever handed out (scans stop here)
  std::uint64_t start_us_ = 0;
  std::uint32_t heuristic_pivots_ = 0;  ///< pivots spent in dives and incumbent improvement
  std::uint32_t strong_pivots_ = 0;     ///< pivots spent in strong-branching trials
  std::uint32_t pump_pivots_ = 0;       ///< pivots spent in the feasibility pump
  std::uint32_t improved_at_ = 0;       ///< incumbent_updates when improve() last ran
};

}  // namespace detail

/// The opt-in stages' entry points (extended_search.cpp): a program that never names
/// extended_search<T>() links none of their code.
template <typename T>
struct SearchExtensions {
  detail::LpStatus (detail::BranchAndBound<T>::*probe)(ProblemView<T>&) noexcept;
  bool (detail::BranchAndBound<T>::*propagate_node)() noexcept;
  void (detail::BranchAndBound<T>::*pump)() noexcept;
  void (detail::BranchAndBound<T>::*strong_branch)(T, detail::Branch<T>*) noexcept;
};

}  // namespace eta::milp
