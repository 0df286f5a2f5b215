// Branch and bound over LpEngine: fixed node pool, iterative loop, best-bound selection with
// depth-first plunging, pseudocost branching (opt-in: reliability branching), warm-started dual
// simplex at every node, reduced-cost tightening from the incumbent, a rounding heuristic and,
// opt-in, node propagation, root probing, diving, a feasibility pump and incumbent improvement.
#include "eta/milp/solver.hpp"
#include "eta/detail/numeric.hpp"
#include "lp_engine.hpp"

namespace eta::milp {

const char* to_string(MilpStatus s) noexcept {
  switch (s) {
    case MilpStatus::Optimal: return "optimal";
    case MilpStatus::GapLimit: return "gap_limit";
    case MilpStatus::NodeLimitFeasible: return "node_limit_feasible";
    case MilpStatus::NodeLimitNoIncumbent: return "node_limit_no_incumbent";
    case MilpStatus::IterationLimitFeasible: return "iteration_limit_feasible";
    case MilpStatus::IterationLimitNoIncumbent: return "iteration_limit_no_incumbent";
    case MilpStatus::TimeLimitFeasible: return "time_limit_feasible";
    case MilpStatus::TimeLimitNoIncumbent: return "time_limit_no_incumbent";
    case MilpStatus::Infeasible: return "infeasible";
    case MilpStatus::Unbounded: return "unbounded";
    case MilpStatus::Numerical: return "numerical";
    case MilpStatus::CapacityExceeded: return "capacity_exceeded";
    case MilpStatus::InvalidInput: return "invalid_input";
    case MilpStatus::kCount: break;
  }
  return "unknown";
}

namespace {

using detail::LpEngine;
using eta::detail::abs_of;
using eta::detail::finite;
using eta::detail::floor_of;
using eta::detail::max_of;
using detail::LpStatus;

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
bool is_feasible(const ProblemView<T>& p, const T* x, T tol, T int_tol) noexcept {
  for (Index j = 0; j < p.cols(); ++j) {
    const T v = x[j];
    if (!finite(v)) return false;
    if (v < p.col_lb(j) - tol * max_of(T(1), abs_of(p.col_lb(j)))) return false;
    if (v > p.col_ub(j) + tol * max_of(T(1), abs_of(p.col_ub(j)))) return false;
    if (p.is_integer(j) && abs_of(v - floor_of(v + T(0.5))) > int_tol) return false;
  }
  for (Index i = 0; i < p.rows(); ++i) {
    T act = T(0);
    T mag = T(1);
    for (std::uint32_t k = p.row_begin(i); k < p.row_end(i); ++k) {
      const T term = p.entry_value(k) * x[p.entry_col(k)];
      act += term;
      mag = max_of(mag, abs_of(term));
    }
    if (act < p.row_lo(i) - tol * max_of(mag, abs_of(p.row_lo(i)))) return false;
    if (act > p.row_hi(i) + tol * max_of(mag, abs_of(p.row_hi(i)))) return false;
  }
  return true;
}

template <typename T>
bool valid_settings(const Settings<T>& s) noexcept {
  const auto pos = [](T v) { return v > T(0) && finite(v); };
  const auto nonneg = [](T v) { return v >= T(0) && finite(v); };
  return pos(s.int_tol) && s.int_tol < T(0.5) && pos(s.primal_tol) && pos(s.dual_tol) &&
         pos(s.pivot_tol) && pos(s.opt_tol) && nonneg(s.abs_gap) && nonneg(s.rel_gap) &&
         s.refactor_period >= 1 && s.max_nodes >= 1;
}

template <typename T>
class BranchAndBound {
 public:
  BranchAndBound(const ProblemView<T>& p, const WorkspaceView<T>& ws, const Settings<T>& s) noexcept
      : p_(p), w_(ws), s_(s), n_(p.cols()), m_(p.rows()), base_rows_(p.rows()),
        lp_(p, ws, s, &res_) {}

  Result<T> run() noexcept;

 private:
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

  bool try_incumbent(const T* x) noexcept;
  bool try_simple_rounding() noexcept;
  void count_locks(Index j, std::uint32_t* down, std::uint32_t* up) const noexcept;
  Index choose_dive(DiveRule rule, bool* up, bool* all_roundable) const noexcept;
  [[gnu::noinline]] void dive(DiveRule rule) noexcept;
  [[gnu::noinline]] void improve() noexcept;
  [[gnu::noinline]] void pump() noexcept;
  // The heuristics, probing and propagation are not inlined: their locals stay off the solver's
  // frame while the caller's heuristic (called from process_node) runs.
  /// Bound propagation over every row from the column bounds in w_.lb/ub (a few passes).
  /// @return false when some row cannot be satisfied within them.
  [[gnu::noinline]] bool propagate() noexcept;
  /// propagate() from the node's bounds, keeping only the integer columns' results.
  bool propagate_node() noexcept {
    for (Index j = 0; j < n_; ++j) {
      w_.lb_save[j] = w_.lb[j];
      w_.ub_save[j] = w_.ub[j];
    }
    const bool ok = propagate();
    for (Index j = 0; j < n_; ++j) {
      if (p_.is_integer(j)) continue;
      w_.lb[j] = w_.lb_save[j];
      w_.ub[j] = w_.ub_save[j];
    }
    return ok;
  }
  /// Probing and implication rows at the root (Settings::probing_rounds); re-solves the root
  /// LP after a round that changed anything. @return the root LP's status.
  [[gnu::noinline]] LpStatus probe() noexcept;
  /// Appends the implication row sign_y * y + sign_x * x <= rhs unless it is there already.
  bool add_implication(Index y, T sign_y, Index x, T sign_x, T rhs, Index round_first_row) noexcept;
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
  void tighten_from_root() noexcept;
  std::int32_t alloc_node() noexcept;
  void release(std::int32_t i) noexcept;
  /// Working column bounds of node i (the root's for i = -1): root bounds plus its path's changes.
  void apply_bounds(std::int32_t i) noexcept;
  LpStatus solve_node_lp() noexcept;
  /// Scans the node's LP point: the best column by pseudocost among those reliable (all of
  /// them when reliability is off) into best (without one: the best estimate of the others,
  /// score -1); the others, best estimate first, into cand when it is given (else only
  /// counted, in *ncand). @return the number of fractional integer columns (0: integral).
  std::uint32_t scan_branching(T z, Branch<T>* best, Candidate<T>* cand, std::uint32_t* ncand) const noexcept;
  /// Strong branching (see Settings::reliability) over the unreliable columns of the current LP
  /// point; may replace best. Not inlined: its candidate list is off the stack while the
  /// heuristics run.
  [[gnu::noinline]] void strong_branch(T z, Branch<T>* best) noexcept;
  bool lp_point_integral() const noexcept;
  std::int32_t select_open() noexcept;
  T best_open_bound() const noexcept;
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
  /// The node `current` whose LP ended with st: pseudocosts, then prune, or record an integral
  /// point, or branch (heuristics, dives, improvement on the way). @return the child to plunge
  /// into, -1 to select from the open nodes, or -2 when the node pool is full.
  std::int32_t process_node(std::int32_t current, LpStatus st) noexcept;
  /// With an incumbent: true (and the status) when the gap to the best open bound is closed.
  bool gap_closed(MilpStatus* st, T* bound) const noexcept;
  Result<T> finish(MilpStatus st, T bound) noexcept;

  const ProblemView<T>& p_;
  WorkspaceView<T> w_;
  const Settings<T>& s_;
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

/// Rounds the integer columns of x and keeps it if feasible and better. @return feasible.
template <typename T>
bool BranchAndBound<T>::try_incumbent(const T* x) noexcept {
  for (Index j = 0; j < n_; ++j) {
    w_.trial[j] = p_.is_integer(j) ? floor_of(x[j] + T(0.5)) : x[j];
  }
  const T tol = T(10) * s_.primal_tol;
  if (!is_feasible(p_, w_.trial, tol, s_.int_tol)) return false;
  const T z = internal_objective(w_.trial);
  if (has_incumbent_ && !(z < incumbent_z_)) return true;
  for (Index j = 0; j < n_; ++j) w_.incumbent[j] = w_.trial[j];
  incumbent_z_ = z;
  has_incumbent_ = true;
  ++res_.incumbent_updates;
  if (root_solved_) tighten_from_root();
  return true;
}

/// Locks of column j: rows that rounding it down (up) could violate.
template <typename T>
void BranchAndBound<T>::count_locks(Index j, std::uint32_t* down, std::uint32_t* up) const noexcept {
  *down = *up = 0;
  for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
    const Index i = w_.col_row[e];
    const T a = p_.entry_value(w_.col_entry[e]);
    const bool lo = finite(p_.row_lo(i)), hi = finite(p_.row_hi(i));
    if (a > T(0)) {
      *down += lo ? 1u : 0u;
      *up += hi ? 1u : 0u;
    } else if (a < T(0)) {
      *down += hi ? 1u : 0u;
      *up += lo ? 1u : 0u;
    }
  }
}

/// Rounds every fractional integer column of the LP point in a direction no row locks (by cost
/// when both are free). @return an incumbent was found.
template <typename T>
bool BranchAndBound<T>::try_simple_rounding() noexcept {
  for (Index j = 0; j < n_; ++j) {
    const T v = w_.x[j];
    w_.trial[j] = v;
    if (!p_.is_integer(j)) continue;
    const T f = v - floor_of(v);
    if (f <= s_.int_tol || f >= T(1) - s_.int_tol) {
      w_.trial[j] = floor_of(v + T(0.5));
      continue;
    }
    std::uint32_t down = 0, up = 0;
    count_locks(j, &down, &up);
    if (down == 0 && (up != 0 || w_.c[j] >= T(0))) {
      w_.trial[j] = floor_of(v);
    } else if (up == 0) {
      w_.trial[j] = floor_of(v) + T(1);
    } else {
      return false;
    }
  }
  const bool had = has_incumbent_;
  const T before = incumbent_z_;
  if (!try_incumbent(w_.trial)) return false;
  return !had || incumbent_z_ < before;
}

/// The column a dive fixes next and its direction; kNoIndex when the LP point is integral.
/// all_roundable: every fractional column can be rounded one way without violating a row.
template <typename T>
Index BranchAndBound<T>::choose_dive(DiveRule rule, bool* up_out, bool* all_roundable) const noexcept {
  Index best = kNoIndex;
  T best_score = infinity<T>();
  *all_roundable = true;
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T v = w_.x[j];
    const T f = v - floor_of(v);
    if (f <= s_.int_tol || f >= T(1) - s_.int_tol) continue;
    std::uint32_t down = 0, up = 0;
    count_locks(j, &down, &up);
    const bool roundable = down == 0 || up == 0;
    *all_roundable = *all_roundable && roundable;
    bool dir_up;
    T score;
    switch (rule) {
      case DiveRule::Guided: {
        dir_up = w_.incumbent[j] > v;
        score = dir_up ? T(1) - f : f;
        break;
      }
      case DiveRule::Fractional: {
        dir_up = f >= T(0.5);
        score = dir_up ? T(1) - f : f;
        break;
      }
      case DiveRule::Coefficient:
      default: {
        dir_up = up < down || (up == down && f >= T(0.5));
        const T dist = dir_up ? T(1) - f : f;
        score = static_cast<T>(dir_up ? up : down) + dist;  // fewest locks, then nearest
        break;
      }
    }
    // Columns that round without harm come last: simple rounding settles them.
    if (roundable) score += T(1e6);
    if (score < best_score) {
      best_score = score;
      best = j;
      *up_out = dir_up;
    }
  }
  return best;
}

/// Dives from the LP optimum of the current node (its bounds in w_.lb/ub); leaves the LP and
/// the working bounds changed (the next node re-applies its own).
template <typename T>
void BranchAndBound<T>::dive(DiveRule rule) noexcept {
  ++res_.dives;
  const std::uint32_t found_before = res_.incumbent_updates;
  for (Index depth = 0; depth < n_ && heuristic_budget_left(); ++depth) {
    bool up = false, all_roundable = false;
    const Index j = choose_dive(rule, &up, &all_roundable);
    if (j == kNoIndex) {
      (void)try_incumbent(w_.x);
      break;
    }
    if (all_roundable && try_simple_rounding()) break;
    const T v = w_.x[j];
    const T old_lb = w_.lb[j], old_ub = w_.ub[j];
    bool ok = false;
    // With node propagation the fixing is propagated too (which the backtrack could not undo:
    // then no backtrack).
    const int attempts = s_.node_propagation ? 1 : 2;
    for (int attempt = 0; attempt < attempts && !ok; ++attempt) {
      w_.lb[j] = old_lb;
      w_.ub[j] = old_ub;
      if (up) {
        w_.lb[j] = floor_of(v) + T(1);
      } else {
        w_.ub[j] = floor_of(v);
      }
      const LpStatus st = s_.node_propagation && !propagate_node() ? LpStatus::Infeasible : heuristic_lp();
      ++res_.dive_lps;
      if (st == LpStatus::Optimal && !prunable(lp_.objective())) {
        ok = true;
      } else if (st != LpStatus::Infeasible && st != LpStatus::Cutoff && st != LpStatus::Optimal) {
        break;  // iteration limit or numerical trouble: the tree handles it
      }
      up = !up;  // one backtrack: the other side of the same column
    }
    if (!ok) break;
  }
  res_.dive_incumbents += res_.incumbent_updates - found_before;
}

/// Incumbent improvement (Settings::improve_incumbent); leaves the LP and the working bounds
/// changed, like a dive.
template <typename T>
void BranchAndBound<T>::improve() noexcept {
  improved_at_ = res_.incumbent_updates;
  for (Index j = 0; j < n_ && has_incumbent_ && heuristic_budget_left(); ++j) {
    if (!p_.is_integer(j) || w_.c[j] == T(0)) continue;
    const T v = w_.incumbent[j] + (w_.c[j] < T(0) ? T(1) : T(-1));  // minimising: cheaper side
    if (v < w_.root_lb[j] || v > w_.root_ub[j]) continue;
    for (Index k = 0; k < n_; ++k) {
      const bool fix = p_.is_integer(k);
      w_.lb[k] = fix ? w_.incumbent[k] : w_.root_lb[k];
      w_.ub[k] = fix ? w_.incumbent[k] : w_.root_ub[k];
    }
    w_.lb[j] = w_.ub[j] = v;
    for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
      const Index i = w_.col_row[e];
      for (std::uint32_t q = p_.row_begin(i); q < p_.row_end(i); ++q) {
        const Index k = p_.entry_col(q);
        if (k == j) continue;
        w_.lb[k] = w_.root_lb[k];
        w_.ub[k] = w_.root_ub[k];
      }
    }
    const std::uint32_t found = res_.incumbent_updates;
    const LpStatus st = heuristic_lp();
    ++res_.improvement_lps;
    if (st == LpStatus::Optimal && !prunable(lp_.objective())) dive(DiveRule::Coefficient);
    if (st == LpStatus::IterationLimit || st == LpStatus::Numerical || st == LpStatus::NeedPrimal) break;
    if (res_.incumbent_updates != found) ++res_.improvements;
  }
}

/// Feasibility pump (Settings::pump_rounds) from the root's LP optimum; leaves the root LP
/// re-solved with the true costs.
template <typename T>
void BranchAndBound<T>::pump() noexcept {
  constexpr std::uint32_t kFlips = 10;  // columns flipped when a rounding repeats
  // Without an incumbent its storage is free: it holds the current rounding (an incumbent
  // found overwrites it, and the pump stops).
  T* rounded = w_.incumbent;
  std::uint32_t integers = 0;
  T cnorm = T(0);
  for (Index j = 0; j < n_; ++j) {
    rounded[j] = p_.is_integer(j) ? floor_of(w_.x[j] + T(0.5)) : w_.x[j];
    integers += p_.is_integer(j) ? 1u : 0u;
    cnorm += w_.c[j] * w_.c[j];
  }
  // The objective's weight in the blend: sqrt(integers) / ||c|| scales it to the distance's.
  T scale = T(0);
  if (cnorm > T(0)) {
    T r = T(1);  // sqrt(integers / cnorm) by Newton's iteration (no libm in the solver)
    const T q = static_cast<T>(integers) / cnorm;
    for (int k = 0; k < 30; ++k) r = T(0.5) * (r + q / r);
    scale = r;
  }
  const std::uint32_t found_before = res_.incumbent_updates;
  constexpr std::uint32_t kHistory = 8;  // roundings remembered for cycle detection
  std::uint32_t history[kHistory] = {};
  std::uint32_t noise = 2463534242u;
  T alpha = T(1);
  // Internal costs: the pump's blend (distance of the integer columns at a bound to the
  // rounding, plus the scaled objective), or the true ones (to judge a point).
  const auto set_true_costs = [&]() {
    for (Index j = 0; j < n_; ++j) w_.c[j] = internal_cost(j);
    lp_.costs_changed();
  };
  const auto set_pump_costs = [&](T weight) {
    for (Index j = 0; j < n_; ++j) {
      T dist = T(0);
      if (p_.is_integer(j)) {
        if (rounded[j] <= w_.root_lb[j]) {
          dist = T(1);
        } else if (rounded[j] >= w_.root_ub[j]) {
          dist = T(-1);
        }
      }
      w_.c[j] = (T(1) - weight) * dist + weight * scale * internal_cost(j);
    }
    lp_.costs_changed();
  };
  // Column j's rounding moved by one away from the rounding, towards v, within its bounds.
  const auto flip = [&](Index j, T v) {
    rounded[j] = rounded[j] > v ? rounded[j] - T(1) : rounded[j] + T(1);
    if (rounded[j] < w_.root_lb[j]) rounded[j] = w_.root_lb[j];
    if (rounded[j] > w_.root_ub[j]) rounded[j] = w_.root_ub[j];
  };
  // The LP point, rounded, as an incumbent (judged with the true costs). @return found.
  const auto try_point = [&]() {
    set_true_costs();
    if (try_incumbent(w_.x)) return true;
    set_pump_costs(alpha);
    return false;
  };
  for (std::uint32_t round = 0; round < s_.pump_rounds && !has_incumbent_; ++round) {
    alpha *= T(0.9);
    set_pump_costs(alpha);
    const std::uint32_t before = res_.iterations;
    const LpStatus st = lp_.solve_primal();
    pump_pivots_ += res_.iterations - before;
    ++res_.pump_lps;
    if (st != LpStatus::Optimal) break;
    if (try_point()) break;  // the LP point rounded is feasible
    // The new rounding; the columns farthest from it, for a flip if it repeats.
    bool same = true;
    Index far[kFlips];
    T far_d[kFlips];
    std::uint32_t nfar = 0;
    for (Index j = 0; j < n_; ++j) {
      if (!p_.is_integer(j)) {
        rounded[j] = w_.x[j];
        continue;
      }
      const T r = floor_of(w_.x[j] + T(0.5));
      same = same && r == rounded[j];
      rounded[j] = r;
      const T d = abs_of(w_.x[j] - r);
      if (d <= T(0.01)) continue;
      std::uint32_t at = nfar;
      while (at > 0 && far_d[at - 1] < d) --at;
      if (at >= kFlips) continue;
      const std::uint32_t last = nfar < kFlips ? nfar : kFlips - 1;
      for (std::uint32_t k = last; k > at; --k) {
        far[k] = far[k - 1];
        far_d[k] = far_d[k - 1];
      }
      far[at] = j;
      far_d[at] = d;
      if (nfar < kFlips) ++nfar;
    }
    // The rounding with the continuous columns re-solved (an LP point rounded rarely satisfies
    // big-M rows exactly): integer columns fixed, the dual simplex from the pump's basis.
    for (Index j = 0; j < n_; ++j) {
      if (p_.is_integer(j)) w_.lb[j] = w_.ub[j] = rounded[j];
    }
    const std::uint32_t fix_before = res_.iterations;
    lp_.sync_nonbasic();
    const LpStatus fixed = lp_.solve_dual(infinity<T>());
    pump_pivots_ += res_.iterations - fix_before;
    ++res_.pump_lps;
    apply_bounds(-1);  // the root's
    if (fixed == LpStatus::Optimal && try_point()) break;
    if (fixed == LpStatus::IterationLimit) break;
    // A rounding seen in the last rounds: a cycle. The last one repeated: flip the columns
    // farthest from it; an older one: perturb every integer column (deterministic noise).
    std::uint32_t h = 2166136261u;
    for (Index j = 0; j < n_; ++j) {
      if (!p_.is_integer(j)) continue;
      h = (h ^ static_cast<std::uint32_t>(static_cast<std::int32_t>(rounded[j]))) * 16777619u;
      h = (h ^ j) * 16777619u;
    }
    bool seen = false;
    for (std::uint32_t k = 0; k < kHistory; ++k) seen = seen || history[k] == h;
    history[round % kHistory] = h;
    if (same) {
      for (std::uint32_t k = 0; k < nfar; ++k) flip(far[k], w_.x[far[k]]);
    } else if (seen) {
      for (Index j = 0; j < n_; ++j) {
        if (!p_.is_integer(j)) continue;
        noise ^= noise << 13;
        noise ^= noise >> 17;
        noise ^= noise << 5;
        const T rho = static_cast<T>(noise % 1000u) / T(1000) - T(0.3);  // in [-0.3, 0.7)
        const T v = w_.x[j];
        if (abs_of(v - rounded[j]) + (rho > T(0) ? rho : T(0)) > T(0.5)) flip(j, v);
      }
    }
  }
  res_.pump_incumbents += res_.incumbent_updates - found_before;
  set_true_costs();
  const std::uint32_t before = res_.iterations;
  (void)lp_.solve_primal();
  pump_pivots_ += res_.iterations - before;
}

template <typename T>
bool BranchAndBound<T>::propagate() noexcept {
  constexpr int kPasses = 4;
  const T tol = T(10) * s_.primal_tol;
  for (int pass = 0; pass < kPasses; ++pass) {
    bool changed = false;
    for (Index i = 0; i < p_.rows(); ++i) {
      const T lo = p_.row_lo(i), hi = p_.row_hi(i);
      T minact = T(0), maxact = T(0);
      std::uint32_t mininf = 0, maxinf = 0;
      for (std::uint32_t e = p_.row_begin(i); e < p_.row_end(i); ++e) {
        const Index j = p_.entry_col(e);
        const T a = p_.entry_value(e);
        const T low = a > T(0) ? w_.lb[j] : w_.ub[j];
        const T high = a > T(0) ? w_.ub[j] : w_.lb[j];
        if (finite(low)) { minact += a * low; } else { ++mininf; }
        if (finite(high)) { maxact += a * high; } else { ++maxinf; }
      }
      if (mininf == 0 && minact > hi + tol * max_of(T(1), abs_of(hi))) return false;
      if (maxinf == 0 && maxact < lo - tol * max_of(T(1), abs_of(lo))) return false;
      if (mininf > 1 && maxinf > 1) continue;
      for (std::uint32_t e = p_.row_begin(i); e < p_.row_end(i); ++e) {
        const Index j = p_.entry_col(e);
        const T a = p_.entry_value(e);
        const bool integer = p_.is_integer(j);
        // a x_j <= hi - (the rest's least activity); a x_j >= lo - (the rest's largest).
        for (int side = 0; side < 2; ++side) {
          const T rhs = side == 0 ? hi : lo;
          const std::uint32_t inf = side == 0 ? mininf : maxinf;
          if (!finite(rhs) || inf > 1) continue;
          const T own = side == 0 ? (a > T(0) ? w_.lb[j] : w_.ub[j]) : (a > T(0) ? w_.ub[j] : w_.lb[j]);
          const bool own_inf = !finite(own);
          if (inf == 1 && !own_inf) continue;  // the infinite contribution is another column's
          const T rest = (side == 0 ? minact : maxact) - (own_inf ? T(0) : a * own);
          T b = (rhs - rest) / a;
          // Rounding slack for the integer columns: the activity's own rounding error.
          const T slack = max_of(s_.int_tol, tol * max_of(T(1), max_of(abs_of(rhs), abs_of(rest))) / abs_of(a));
          const bool upper = (side == 0) == (a > T(0));  // the bound this side gives x_j
          if (upper) {
            if (integer) b = floor_of(b + slack);
            if (b < w_.ub[j] - T(1e-6) * max_of(T(1), abs_of(b))) {
              w_.ub[j] = b;
              changed = true;
            }
          } else {
            if (integer) b = -floor_of(-b + slack);
            if (b > w_.lb[j] + T(1e-6) * max_of(T(1), abs_of(b))) {
              w_.lb[j] = b;
              changed = true;
            }
          }
          if (w_.lb[j] > w_.ub[j] + tol * max_of(T(1), abs_of(w_.ub[j]))) return false;
        }
      }
    }
    if (!changed) break;
  }
  return true;
}

template <typename T>
bool BranchAndBound<T>::add_implication(Index y, T sign_y, Index x, T sign_x, T rhs,
                                        Index round_first_row) noexcept {
  for (Index i = round_first_row; i < p_.rows(); ++i) {  // found from both ends: once
    const std::uint32_t e = p_.row_begin(i);
    if (p_.row_end(i) != e + 2 || p_.row_hi(i) != rhs) continue;
    const Index c0 = p_.entry_col(e), c1 = p_.entry_col(e + 1);
    const T v0 = p_.entry_value(e), v1 = p_.entry_value(e + 1);
    if ((c0 == y && v0 == sign_y && c1 == x && v1 == sign_x) || (c0 == x && v0 == sign_x && c1 == y && v1 == sign_y)) {
      return false;
    }
  }
  const Index max_rows = p_.max_rows() < w_.max_rows ? p_.max_rows() : w_.max_rows;
  const std::uint32_t max_nnz = p_.max_nnz() < w_.max_nnz ? p_.max_nnz() : w_.max_nnz;
  if (p_.rows() >= max_rows || p_.nnz() + 2u > max_nnz || n_ + std::uint32_t{p_.rows()} + 1u >= kNoIndex) {
    return false;
  }
  ProblemView<T> rows = p_;  // the same storage: the row goes into the caller's problem
  const Entry<T> entries[2] = {Entry<T>{y, sign_y}, Entry<T>{x, sign_x}};
  (void)rows.add_row(Span<const Entry<T>>(entries, 2), -infinity<T>(), rhs);
  ++res_.cuts;
  return true;
}

template <typename T>
LpStatus BranchAndBound<T>::probe() noexcept {
  const T cut_tol = T(1e-3);
  const auto binary = [&](Index j) { return p_.is_integer(j) && w_.root_lb[j] == T(0) && w_.root_ub[j] == T(1); };
  const auto reset_bounds = [&]() { apply_bounds(-1); };  // the root's
  LpStatus st = LpStatus::Optimal;
  for (std::uint32_t round = 0; round < s_.probing_rounds; ++round) {
    const Index first = p_.rows();
    const std::uint32_t cuts_before = res_.cuts, fixed_before = res_.probing_fixed;
    for (Index z = 0; z < n_; ++z) {
      if (!binary(z)) continue;
      // Side 0 into lb_save/ub_save, side 1 stays in lb/ub.
      reset_bounds();
      w_.ub[z] = T(0);
      const bool ok0 = propagate();
      for (Index j = 0; j < n_; ++j) {
        w_.lb_save[j] = w_.lb[j];
        w_.ub_save[j] = w_.ub[j];
      }
      reset_bounds();
      w_.lb[z] = T(1);
      const bool ok1 = propagate();
      if (!ok0 && !ok1) {
        reset_bounds();
        return LpStatus::Infeasible;
      }
      if (!ok0 || !ok1) {
        w_.root_lb[z] = w_.root_ub[z] = ok0 ? T(0) : T(1);
        ++res_.probing_fixed;
        continue;
      }
      for (Index k = 0; k < n_; ++k) {  // integer bounds both sides imply
        if (k == z || !p_.is_integer(k)) continue;
        const T lo = w_.lb_save[k] < w_.lb[k] ? w_.lb_save[k] : w_.lb[k];
        const T hi = w_.ub_save[k] > w_.ub[k] ? w_.ub_save[k] : w_.ub[k];
        if (lo > w_.root_lb[k]) {
          w_.root_lb[k] = lo;
          ++res_.probing_fixed;
        }
        if (hi < w_.root_ub[k]) {
          w_.root_ub[k] = hi;
          ++res_.probing_fixed;
        }
      }
      const T xz = w_.x[z];
      for (Index y = 0; y < n_; ++y) {
        if (y == z || !binary(y)) continue;
        const T xy = w_.x[y];
        for (int v = 0; v < 2; ++v) {
          const T lo = v == 0 ? w_.lb_save[y] : w_.lb[y];
          const T hi = v == 0 ? w_.ub_save[y] : w_.ub[y];
          if (lo != hi) continue;
          const bool one = lo == T(1);
          // z = v implies y = (one): as a row, and its violation at the LP point.
          if (v == 1 && !one) {
            if (xy + xz - T(1) > cut_tol) (void)add_implication(y, T(1), z, T(1), T(1), first);
          } else if (v == 1 && one) {
            if (xz - xy > cut_tol) (void)add_implication(y, T(-1), z, T(1), T(0), first);
          } else if (v == 0 && !one) {
            if (xy - xz > cut_tol) (void)add_implication(y, T(1), z, T(-1), T(0), first);
          } else {
            if (T(1) - xy - xz > cut_tol) (void)add_implication(y, T(-1), z, T(-1), T(-1), first);
          }
        }
      }
    }
    reset_bounds();
    if (res_.cuts == cuts_before && res_.probing_fixed == fixed_before) break;
    for (Index i = m_; i < p_.rows(); ++i) {
      w_.lb[n_ + i] = p_.row_lo(i);
      w_.ub[n_ + i] = p_.row_hi(i);
    }
    if (p_.rows() != m_) {
      lp_.rows_added();
      m_ = p_.rows();
    }
    lp_.sync_nonbasic();
    st = lp_.solve_dual(infinity<T>());
    if (st == LpStatus::NeedPrimal || st == LpStatus::Numerical) {
      lp_.set_slack_basis();
      st = lp_.solve_primal();
    }
    if (st != LpStatus::Optimal) return st;
  }
  return st;
}

template <typename T>
void BranchAndBound<T>::tighten_from_root() noexcept {
  // Reduced-cost tightening: moving a column nonbasic at the root by t costs at least d_j * t.
  const T slack = cutoff() - root_z_;
  if (!(slack >= T(0)) || !finite(slack)) return;
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T dj = w_.root_d[j];
    if (dj > s_.dual_tol && finite(w_.root_lb[j])) {
      const T ub = w_.root_lb[j] + floor_of(slack / dj + s_.int_tol);
      if (ub < w_.root_ub[j]) w_.root_ub[j] = ub;
    } else if (dj < -s_.dual_tol && finite(w_.root_ub[j])) {
      const T lb = w_.root_ub[j] - floor_of(slack / -dj + s_.int_tol);
      if (lb > w_.root_lb[j]) w_.root_lb[j] = lb;
    }
  }
}

template <typename T>
std::int32_t BranchAndBound<T>::alloc_node() noexcept {
  // Released slots first (LIFO), then untouched ones: the pool needs no initialisation pass.
  std::int32_t i;
  if (free_head_ >= 0) {
    i = free_head_;
    free_head_ = w_.nodes[i].parent;
  } else if (used_ < w_.max_nodes) {
    i = static_cast<std::int32_t>(used_++);
  } else {
    return -1;
  }
  w_.nodes[i] = Node<T>{};
  w_.nodes[i].state = NodeState::Open;
  ++open_;
  if (open_ > res_.max_open_nodes) res_.max_open_nodes = open_;
  return i;
}

template <typename T>
void BranchAndBound<T>::release(std::int32_t i) noexcept {
  // A finished node is freed; a parent whose last child went is freed too (iteratively).
  if (w_.nodes[i].state == NodeState::Open) --open_;
  while (i >= 0) {
    const std::int32_t parent = w_.nodes[i].parent;
    w_.nodes[i].state = NodeState::Free;
    w_.nodes[i].parent = free_head_;
    free_head_ = i;
    if (parent < 0) break;
    Node<T>& up = w_.nodes[parent];
    if (--up.live_children != 0) break;
    i = parent;
  }
}

template <typename T>
void BranchAndBound<T>::apply_bounds(std::int32_t i) noexcept {
  for (Index j = 0; j < n_; ++j) {
    w_.lb[j] = w_.root_lb[j];
    w_.ub[j] = w_.root_ub[j];
  }
  for (std::int32_t k = i; k >= 0; k = w_.nodes[k].parent) {
    const Node<T>& nd = w_.nodes[k];
    if (nd.var == kNoIndex) continue;
    if (nd.up != 0) {
      if (nd.value > w_.lb[nd.var]) w_.lb[nd.var] = nd.value;
    } else {
      if (nd.value < w_.ub[nd.var]) w_.ub[nd.var] = nd.value;
    }
  }
}

template <typename T>
LpStatus BranchAndBound<T>::solve_node_lp() noexcept {
  for (Index j = 0; j < n_; ++j) {
    if (w_.lb[j] > w_.ub[j]) return LpStatus::Infeasible;
  }
  lp_.sync_nonbasic();
  LpStatus st = lp_.solve_dual(cutoff());
  if (st == LpStatus::NeedPrimal || st == LpStatus::Numerical) {
    lp_.set_slack_basis();
    st = lp_.solve_primal();
    if (st == LpStatus::Optimal && prunable(lp_.objective())) st = LpStatus::Cutoff;
  }
  return st;
}

template <typename T>
std::uint32_t BranchAndBound<T>::scan_branching(T z, Branch<T>* best, Candidate<T>* cand,
                                                std::uint32_t* ncand) const noexcept {
  // Mean pseudocost per direction, for columns never branched on yet.
  T mean[2] = {T(0), T(0)};
  std::uint32_t known[2] = {0, 0};
  for (Index j = 0; j < n_; ++j) {
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      const std::uint8_t cnt = w_.pc_count[2u * j + dir];
      if (cnt == 0) continue;
      mean[dir] += w_.pc_sum[2u * j + dir] / static_cast<T>(cnt);
      ++known[dir];
    }
  }
  const bool use_pc = known[0] > 0 && known[1] > 0;
  for (std::uint32_t dir = 0; dir < 2; ++dir) {
    if (known[dir] > 0) mean[dir] /= static_cast<T>(known[dir]);
  }
  const std::uint32_t max_cand = s_.strong_candidates < kMaxStrongCandidates ? s_.strong_candidates
                                                                             : kMaxStrongCandidates;
  *ncand = 0;
  std::uint32_t fractional = 0;
  Index fallback = kNoIndex;
  T fallback_value = T(0), fallback_score = T(-1);
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T v = w_.x[j];
    const T f = v - floor_of(v);
    if (f <= s_.int_tol || f >= T(1) - s_.int_tol) continue;
    ++fractional;
    const std::uint8_t cd = w_.pc_count[2u * j];
    const std::uint8_t cu = w_.pc_count[2u * j + 1];
    T score;
    if (use_pc) {
      const T pd = cd > 0 ? w_.pc_sum[2u * j] / static_cast<T>(cd) : mean[0];
      const T pu = cu > 0 ? w_.pc_sum[2u * j + 1] / static_cast<T>(cu) : mean[1];
      score = max_of(pd * f, T(kMinGain)) * max_of(pu * (T(1) - f), T(kMinGain));
    } else {
      score = f < T(0.5) ? f : T(1) - f;
    }
    const bool reliable = s_.reliability == 0 || max_cand == 0 ||
                          (cd >= s_.reliability && cu >= s_.reliability);
    if (reliable) {
      if (score > best->score) {
        best->var = j;
        best->value = v;
        best->score = score;
      }
      continue;
    }
    if (score > fallback_score) {
      fallback = j;
      fallback_value = v;
      fallback_score = score;
    }
    if (cand == nullptr) {
      if (*ncand < max_cand) ++*ncand;
      continue;
    }
    // Unreliable: kept in the list if among the max_cand best estimates (insertion, stable).
    std::uint32_t at = *ncand;
    while (at > 0 && cand[at - 1].estimate < score) --at;
    if (at >= max_cand) continue;
    const std::uint32_t last = *ncand < max_cand ? *ncand : max_cand - 1;
    for (std::uint32_t k = last; k > at; --k) cand[k] = cand[k - 1];
    cand[at] = Candidate<T>{j, v, score};
    if (*ncand < max_cand) ++*ncand;
  }
  if (best->var == kNoIndex && fallback != kNoIndex) {
    best->var = fallback;
    best->value = fallback_value;
  }
  best->bound[0] = best->bound[1] = z;
  return fractional;
}

template <typename T>
bool BranchAndBound<T>::lp_point_integral() const noexcept {
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T f = w_.x[j] - floor_of(w_.x[j]);
    if (f > s_.int_tol && f < T(1) - s_.int_tol) return false;
  }
  return true;
}

template <typename T>
void BranchAndBound<T>::strong_branch(T z, Branch<T>* best) noexcept {
  Candidate<T> cand[kMaxStrongCandidates];
  std::uint32_t ncand = 0;
  Branch<T> unused;
  (void)scan_branching(z, &unused, cand, &ncand);
  const std::uint32_t tree_nodes = res_.nodes > 0 ? res_.nodes : 1u;
  const std::uint32_t mean_pivots = (res_.iterations - heuristic_pivots_ - pump_pivots_ - strong_pivots_) / tree_nodes;
  const std::uint32_t cap = s_.strong_pivots != 0 ? s_.strong_pivots : max_of(std::uint32_t{10}, 2u * mean_pivots);
  std::uint32_t since_best = 0;
  for (std::uint32_t k = 0; k < ncand; ++k) {
    const Index j = cand[k].var;
    const T v = cand[k].value;
    const T f = v - floor_of(v);
    T bound[2] = {z, z};
    bool open[2] = {true, true};
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      const T old_lb = w_.lb[j], old_ub = w_.ub[j];
      if (dir == 0) {
        w_.ub[j] = floor_of(v);
      } else {
        w_.lb[j] = floor_of(v) + T(1);
      }
      lp_.sync_nonbasic();
      const std::uint32_t before = res_.iterations;
      const LpStatus st = lp_.solve_dual(cutoff(), cap);
      strong_pivots_ += res_.iterations - before;
      ++res_.strong_lps;
      if (st == LpStatus::Optimal || st == LpStatus::PivotCap) {
        bound[dir] = max_of(lp_.objective(), z);
        if (st == LpStatus::Optimal && !prunable(bound[dir]) && lp_point_integral()) (void)try_incumbent(w_.x);
        open[dir] = !prunable(bound[dir]);
      } else if (st == LpStatus::Infeasible || st == LpStatus::Cutoff) {
        open[dir] = false;
      }
      w_.lb[j] = old_lb;
      w_.ub[j] = old_ub;
      if (st != LpStatus::Optimal && st != LpStatus::PivotCap && st != LpStatus::Infeasible &&
          st != LpStatus::Cutoff) {
        return;  // iteration limit or numerical trouble: the pseudocosts decide
      }
    }
    // The trials are pseudocost observations (a capped one: a lower bound of the gain).
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      if (!open[dir]) continue;
      const std::uint32_t slot = 2u * j + dir;
      const T dist = dir == 0 ? f : T(1) - f;
      if (w_.pc_count[slot] < 0xFF) {
        w_.pc_sum[slot] += (bound[dir] - z) / dist;
        ++w_.pc_count[slot];
      }
    }
    Branch<T> measured;
    measured.var = j;
    measured.value = v;
    measured.measured = true;
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      measured.bound[dir] = bound[dir];
      measured.open[dir] = open[dir];
    }
    if (!open[0] || !open[1]) {
      // A closed side: branch here at once (one child, or none when both closed).
      res_.strong_closed += (open[0] ? 0u : 1u) + (open[1] ? 0u : 1u);
      *best = measured;
      return;
    }
    measured.score = max_of(bound[0] - z, T(kMinGain)) * max_of(bound[1] - z, T(kMinGain));
    if (measured.score > best->score) {
      *best = measured;
      since_best = 0;
    } else if (++since_best >= s_.strong_lookahead) {
      return;
    }
  }
}

template <typename T>
T BranchAndBound<T>::best_open_bound() const noexcept {
  T b = infinity<T>();
  for (std::uint32_t i = 0; i < used_; ++i) {
    if (w_.nodes[i].state == NodeState::Open && w_.nodes[i].bound < b) b = w_.nodes[i].bound;
  }
  return b;
}

template <typename T>
std::int32_t BranchAndBound<T>::select_open() noexcept {
  std::int32_t best = -1;
  for (std::uint32_t u = 0; u < used_; ++u) {
    const auto i = static_cast<std::int32_t>(u);
    if (w_.nodes[i].state != NodeState::Open) continue;
    if (prunable(w_.nodes[i].bound)) {
      if (user_gap_prune(w_.nodes[i].bound)) gap_pruned_ = true;
      release(i);
      continue;
    }
    // Best bound; on equal bounds the deepest node (nearer to an integer point).
    if (best < 0 || w_.nodes[i].bound < w_.nodes[best].bound ||
        (w_.nodes[i].bound == w_.nodes[best].bound && w_.nodes[i].depth > w_.nodes[best].depth)) {
      best = i;
    }
  }
  return best;
}

template <typename T>
Result<T> BranchAndBound<T>::finish(MilpStatus st, T bound) noexcept {
  // LPs lost because a basis factorization did not fit the factor pool: a capacity verdict.
  if (st == MilpStatus::Numerical && lp_.factor_full()) st = MilpStatus::CapacityExceeded;
  res_.status = st;
  if (lp_.factor_peak() > res_.factor_nnz_max) res_.factor_nnz_max = lp_.factor_peak();
  if (has_incumbent_) {
    res_.x = w_.incumbent;
    res_.objective = external(incumbent_z_);
    if (bound > incumbent_z_) bound = incumbent_z_;
  } else {
    res_.objective = p_.sense() == Sense::Maximize ? -infinity<T>() : infinity<T>();
  }
  res_.best_bound = external(bound);
  res_.gap = has_incumbent_ ? abs_of(res_.objective - res_.best_bound) : infinity<T>();
  ProblemView<T> rows = p_;
  rows.truncate_rows(base_rows_);  // the probing rows leave the caller's problem as it was
  return res_;
}

template <typename T>
bool BranchAndBound<T>::init_search() noexcept {
  integral_objective_ = true;
  for (Index j = 0; j < n_; ++j) {
    T lb = p_.col_lb(j);
    T ub = p_.col_ub(j);
    if (p_.is_integer(j)) {
      if (finite(lb)) lb = -floor_of(-lb + s_.int_tol);
      if (finite(ub)) ub = floor_of(ub + s_.int_tol);
    }
    if (lb > ub) return false;
    w_.root_lb[j] = w_.lb[j] = lb;
    w_.root_ub[j] = w_.ub[j] = ub;
    w_.c[j] = internal_cost(j);
    const T cj = w_.c[j];
    if (cj != T(0) && (!p_.is_integer(j) || floor_of(cj) != cj)) integral_objective_ = false;
    w_.pc_sum[2u * j] = w_.pc_sum[2u * j + 1] = T(0);
  }
  for (Index i = 0; i < m_; ++i) {
    w_.lb[n_ + i] = p_.row_lo(i);
    w_.ub[n_ + i] = p_.row_hi(i);
  }
  for (std::uint32_t k = 0; k < 2u * n_; ++k) w_.pc_count[k] = 0;
  free_head_ = -1;
  used_ = 0;
  return true;
}

template <typename T>
LpStatus BranchAndBound<T>::solve_root() noexcept {
  // The dual simplex from the slack basis is dual feasible once every column with a cost is at
  // its better bound (which needs those bounds finite); else the primal simplex.
  lp_.set_slack_basis();
  LpStatus st = lp_.solve_dual(infinity<T>());
  if (st == LpStatus::NeedPrimal || st == LpStatus::Numerical) {
    lp_.set_slack_basis();
    st = lp_.solve_primal();
  }
  return st;
}

template <typename T>
std::int32_t BranchAndBound<T>::process_node(std::int32_t current, LpStatus st) noexcept {
  Node<T>& nd = w_.nodes[current];
  const T z = st == LpStatus::Optimal ? lp_.objective() : infinity<T>();
  if (st == LpStatus::Optimal && nd.var != kNoIndex && nd.frac > T(0)) {
    const std::uint32_t slot = 2u * nd.var + nd.up;
    if (w_.pc_count[slot] < 0xFF) {
      w_.pc_sum[slot] += max_of(z - nd.bound, T(0)) / nd.frac;
      ++w_.pc_count[slot];
    }
  }
  if (st == LpStatus::Numerical || st == LpStatus::Unbounded || st == LpStatus::NeedPrimal) {
    lost_nodes_ = true;
    release(current);
    return -1;
  }
  if (st != LpStatus::Optimal || prunable(z)) {
    if (st == LpStatus::Optimal && user_gap_prune(z)) gap_pruned_ = true;
    release(current);
    return -1;
  }
  Branch<T> br;  // nothing reliable: the best estimate until strong branching says
  std::uint32_t unreliable = 0;
  if (scan_branching(z, &br, nullptr, &unreliable) == 0) {
    if (!try_incumbent(w_.x)) lost_nodes_ = true;  // integral LP point that fails the check
    release(current);
    return -1;
  }
  // Heuristics on the node's LP point (they may move the LP and the working bounds).
  if (s_.use_rounding_heuristic) try_incumbent(w_.x);
  if (s_.heuristic != nullptr && (res_.nodes == 1 || res_.nodes % max_of(s_.heuristic_period, std::uint32_t{1}) == 0)) {
    const T* h = s_.heuristic(s_.heuristic_ctx, w_.x);
    if (h != nullptr) (void)try_incumbent(h);
  }
  bool moved = false;
  if (s_.pump_rounds != 0 && res_.nodes == 1 && !has_incumbent_) {
    pump();
    moved = true;
  }
  if (s_.dive_period != 0 && (res_.nodes == 1 || res_.nodes % s_.dive_period == 0)) {
    // By turns; guided needs an incumbent.
    DiveRule rule = static_cast<DiveRule>(res_.dives % 3u);
    if (rule == DiveRule::Guided && !has_incumbent_) rule = DiveRule::Fractional;
    dive(rule);
    moved = true;
  }
  if (s_.improve_incumbent && has_incumbent_ && res_.incumbent_updates != improved_at_) {
    improve();
    moved = true;
  }
  if (prunable(z)) {  // an incumbent found above closes the node
    if (user_gap_prune(z)) gap_pruned_ = true;
    release(current);
    return -1;
  }
  if (unreliable > 0) {
    bool have_point = true;
    if (moved) {  // the heuristics moved the LP: the node's point again (warm start)
      apply_bounds(current);
      if (s_.node_propagation) (void)propagate_node();  // as its LP was solved (same result)
      lp_.sync_nonbasic();
      have_point = lp_.solve_dual(infinity<T>()) == LpStatus::Optimal;
    }
    if (have_point) strong_branch(z, &br);
  }
  const int children = (br.open[0] ? 1 : 0) + (br.open[1] ? 1 : 0);
  if (children == 0) {
    release(current);
    return -1;
  }
  std::int32_t child[2] = {-1, -1};
  for (std::uint32_t dir = 0; dir < 2; ++dir) {
    if (!br.open[dir]) continue;
    child[dir] = alloc_node();
    if (child[dir] < 0) {
      if (dir == 1 && child[0] >= 0) release(child[0]);
      return -2;
    }
  }
  const T v = br.value;
  const T frac = v - floor_of(v);
  Node<T>& nref = w_.nodes[current];
  nref.state = NodeState::Branched;
  nref.live_children = static_cast<std::uint16_t>(children);
  --open_;
  const auto depth = static_cast<std::uint16_t>(nref.depth + 1u);
  for (std::uint32_t dir = 0; dir < 2; ++dir) {
    if (child[dir] < 0) continue;
    Node<T>& c = w_.nodes[child[dir]];
    c.parent = current;
    c.var = br.var;
    c.up = static_cast<std::uint8_t>(dir);
    c.value = dir == 0 ? floor_of(v) : floor_of(v) + T(1);
    c.frac = br.measured ? T(0) : (dir == 0 ? frac : T(1) - frac);  // 0: no pseudocost update
    c.bound = br.bound[dir];
    c.depth = depth;
  }
  if (child[0] < 0) return child[1];
  if (child[1] < 0) return child[0];
  return frac >= T(0.5) ? child[1] : child[0];  // plunge towards the nearer integer
}

template <typename T>
bool BranchAndBound<T>::gap_closed(MilpStatus* st, T* bound) const noexcept {
  if (!has_incumbent_) return false;
  const T b = best_open_bound();
  const T gap = incumbent_z_ - b;
  const T scale = max_of(T(1), abs_of(incumbent_z_));
  if (gap > s_.abs_gap && gap > s_.rel_gap * scale) return false;
  *st = gap <= proof_tol() && !lost_nodes_ ? MilpStatus::Optimal : MilpStatus::GapLimit;
  *bound = b;
  return true;
}

template <typename T>
Result<T> BranchAndBound<T>::run() noexcept {
  if (s_.clock != nullptr) start_us_ = s_.clock(s_.clock_ctx);
  if (!init_search()) return finish(MilpStatus::Infeasible, infinity<T>());
  if (s_.initial_solution != nullptr) try_incumbent(s_.initial_solution);
  LpStatus st = solve_root();
  res_.nodes = 1;
  switch (st) {
    case LpStatus::Optimal: break;
    case LpStatus::Infeasible: return finish(MilpStatus::Infeasible, infinity<T>());
    case LpStatus::Unbounded: return finish(MilpStatus::Unbounded, -infinity<T>());
    case LpStatus::IterationLimit: return finish(stop_status(Limit::Iterations), -infinity<T>());
    default: return finish(MilpStatus::Numerical, -infinity<T>());
  }
  if (s_.probing_rounds != 0) {
    st = probe();
    switch (st) {
      case LpStatus::Optimal: break;
      case LpStatus::Infeasible: return finish(MilpStatus::Infeasible, infinity<T>());
      case LpStatus::IterationLimit: return finish(stop_status(Limit::Iterations), -infinity<T>());
      default: return finish(MilpStatus::Numerical, -infinity<T>());
    }
  }
  root_z_ = lp_.objective();
  root_solved_ = true;
  for (Index j = 0; j < n_; ++j) w_.root_d[j] = w_.var_state[j] == detail::kBasic ? T(0) : w_.d[j];
  tighten_from_root();

  std::int32_t current = alloc_node();
  w_.nodes[current].parent = -1;
  w_.nodes[current].var = kNoIndex;
  w_.nodes[current].bound = root_z_;
  bool have_lp = true;  // the LP of `current` is solved, status st
  for (;;) {
    if (current >= 0) {
      if (!have_lp) {  // the limits are checked before every node LP still to solve
        Limit why = Limit::Nodes;
        if (limit_before_node(&why)) return finish(stop_status(why), best_open_bound());
        apply_bounds(current);
        if (s_.node_propagation && !propagate_node()) {
          st = LpStatus::Infeasible;
          ++res_.propagation_pruned;
        } else {
          st = solve_node_lp();
        }
        ++res_.nodes;
      }
      if (st == LpStatus::IterationLimit) return finish(stop_status(Limit::Iterations), best_open_bound());
      current = process_node(current, st);
      if (current == -2) return finish(stop_status(Limit::Pool), best_open_bound());
      have_lp = false;
    }
    if (current < 0) {
      current = select_open();
      have_lp = false;
      if (current < 0) break;
    }
    MilpStatus done = MilpStatus::Optimal;
    T bound = T(0);
    if (gap_closed(&done, &bound)) return finish(done, bound);
  }
  if (!has_incumbent_) return finish(lost_nodes_ ? MilpStatus::Numerical : MilpStatus::Infeasible, infinity<T>());
  if (lost_nodes_) return finish(MilpStatus::Numerical, incumbent_z_);
  return finish(gap_pruned_ ? MilpStatus::GapLimit : MilpStatus::Optimal, incumbent_z_);
}

template <typename T>
bool fits(const ProblemView<T>& p, const WorkspaceView<T>& ws) noexcept {
  return p.rows() <= ws.max_rows && p.cols() <= ws.max_cols && p.nnz() <= ws.max_nnz;
}

}  // namespace

template <typename T>
Result<T> solve(const ProblemView<T>& p, const WorkspaceView<T>& ws, const Settings<T>& settings) noexcept {
  Result<T> r{};
  if (p.build_status() == Status::CapacityExceeded || !fits(p, ws)) {
    r.status = MilpStatus::CapacityExceeded;
    return r;
  }
  if (p.build_status() != Status::Ok || !valid_settings(settings) || !finite(p.objective_offset())) {
    r.status = MilpStatus::InvalidInput;
    return r;
  }
  for (Index j = 0; j < p.cols(); ++j) {
    const T lb = p.col_lb(j);
    const T ub = p.col_ub(j);
    if (lb != lb || ub != ub || !(lb <= ub) || !finite(p.cost(j))) {
      r.status = MilpStatus::InvalidInput;
      return r;
    }
  }
  BranchAndBound<T> bb(p, ws, settings);
  return bb.run();
}

template Result<float> solve(const ProblemView<float>&, const WorkspaceView<float>&, const Settings<float>&) noexcept;
template Result<double> solve(const ProblemView<double>&, const WorkspaceView<double>&,
                              const Settings<double>&) noexcept;

}  // namespace eta::milp
