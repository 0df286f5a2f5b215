// The branch-and-bound driver: the root, the node loop, the limits and statuses, the incumbent.
// Best-bound node selection with depth-first plunging, warm-started dual simplex at every node,
// reduced-cost tightening from the incumbent (tree.cpp), pseudocost branching (branching.cpp),
// the node heuristics (node_heuristics.cpp) and, through SearchExtensions, the opt-in stages.
#include "search.hpp"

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
    case MilpStatus::NumericalFeasible: return "numerical_feasible";
    case MilpStatus::CapacityExceeded: return "capacity_exceeded";
    case MilpStatus::InvalidInput: return "invalid_input";
    case MilpStatus::kCount: break;
  }
  return "unknown";
}

namespace detail {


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

template <typename T>
Result<T> BranchAndBound<T>::finish(MilpStatus st, T bound) noexcept {
  // LPs lost because a basis factorization did not fit the factor pool: a capacity verdict.
  if ((st == MilpStatus::Numerical || st == MilpStatus::NumericalFeasible) && lp_.factor_full()) st = MilpStatus::CapacityExceeded;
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
  problem_.truncate_rows(base_rows_);  // the probing rows leave the caller's problem as it was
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
void BranchAndBound<T>::observe_pseudocost(const Node<T>& nd, T z) noexcept {
  if (nd.var == kNoIndex || !(nd.frac > T(0))) return;
  const std::uint32_t slot = 2u * nd.var + nd.up;
  if (w_.pc_count[slot] < 0xFF) {
    w_.pc_sum[slot] += max_of(z - nd.bound, T(0)) / nd.frac;
    ++w_.pc_count[slot];
  }
}

template <typename T>
bool BranchAndBound<T>::node_heuristics() noexcept {
  if (s_.use_rounding_heuristic) try_incumbent(w_.x);
  if (s_.heuristic != nullptr && (res_.nodes == 1 || res_.nodes % max_of(s_.heuristic_period, std::uint32_t{1}) == 0)) {
    const T* h = s_.heuristic(s_.heuristic_ctx, w_.x);
    if (h != nullptr) (void)try_incumbent(h);
  }
  bool moved = false;
  if (s_.pump_rounds != 0 && res_.nodes == 1 && !has_incumbent_) {
    (this->*ext_->pump)();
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
  return moved;
}

template <typename T>
std::int32_t BranchAndBound<T>::process_node(std::int32_t current, LpStatus st) noexcept {
  const T z = st == LpStatus::Optimal ? lp_.objective() : infinity<T>();
  if (st == LpStatus::Optimal) observe_pseudocost(w_.nodes[current], z);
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
  const bool moved = node_heuristics();
  if (prunable(z)) {  // an incumbent found above closes the node
    if (user_gap_prune(z)) gap_pruned_ = true;
    release(current);
    return -1;
  }
  if (unreliable > 0) {
    bool have_point = true;
    if (moved) {  // the heuristics moved the LP: the node's point again (warm start)
      apply_bounds(current);
      if (s_.node_propagation) (void)call_propagate_node();  // as its LP was solved (same result)
      lp_.sync_nonbasic();
      have_point = lp_.solve_dual(infinity<T>()) == LpStatus::Optimal;
    }
    if (have_point) (this->*ext_->strong_branch)(z, &br);
  }
  return branch_on(current, br);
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
bool BranchAndBound<T>::root(Result<T>* out) noexcept {
  if (!init_search()) {
    *out = finish(MilpStatus::Infeasible, infinity<T>());
    return false;
  }
  if (s_.initial_solution != nullptr) try_incumbent(s_.initial_solution);
  LpStatus st = solve_root();
  res_.nodes = 1;
  const bool probed = st == LpStatus::Optimal && s_.probing_rounds != 0;
  if (probed) st = (this->*ext_->probe)(problem_);
  switch (st) {
    case LpStatus::Optimal: break;
    case LpStatus::Infeasible: *out = finish(MilpStatus::Infeasible, infinity<T>()); return false;
    case LpStatus::IterationLimit: *out = finish(stop_status(Limit::Iterations), -infinity<T>()); return false;
    case LpStatus::Unbounded:  // the root LP's; probing's rows cannot make it unbounded
      if (!probed) {
        *out = finish(MilpStatus::Unbounded, -infinity<T>());
        return false;
      }
      [[fallthrough]];
    default: *out = finish(MilpStatus::Numerical, -infinity<T>()); return false;
  }
  root_z_ = lp_.objective();
  root_solved_ = true;
  for (Index j = 0; j < n_; ++j) w_.root_d[j] = w_.var_state[j] == kBasic ? T(0) : w_.d[j];
  tighten_from_root();
  return true;
}

template <typename T>
Result<T> BranchAndBound<T>::run() noexcept {
  if (s_.clock != nullptr) start_us_ = s_.clock(s_.clock_ctx);
  Result<T> ended{};
  if (!root(&ended)) return ended;
  std::int32_t current = alloc_node();
  w_.nodes[current].parent = -1;
  w_.nodes[current].var = kNoIndex;
  w_.nodes[current].bound = root_z_;
  bool have_lp = true;  // the LP of `current` is solved, status st
  LpStatus st = LpStatus::Optimal;
  for (;;) {
    if (current >= 0) {
      if (!have_lp) {  // the limits are checked before every node LP still to solve
        Limit why = Limit::Nodes;
        if (limit_before_node(&why)) return finish(stop_status(why), best_open_bound());
        apply_bounds(current);
        if (s_.node_propagation && !call_propagate_node()) {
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
  if (lost_nodes_) return finish(MilpStatus::NumericalFeasible, incumbent_z_);
  return finish(gap_pruned_ ? MilpStatus::GapLimit : MilpStatus::Optimal, incumbent_z_);
}

template bool is_feasible(const ProblemView<float>&, const float*, float, float) noexcept;
template bool is_feasible(const ProblemView<double>&, const double*, double, double) noexcept;
template bool BranchAndBound<float>::try_incumbent(const float*) noexcept;
template bool BranchAndBound<double>::try_incumbent(const double*) noexcept;

}  // namespace detail

namespace {

using eta::detail::finite;

template <typename T>
bool valid_settings(const Settings<T>& s) noexcept {
  const auto pos = [](T v) { return v > T(0) && finite(v); };
  const auto nonneg = [](T v) { return v >= T(0) && finite(v); };
  const bool wants_extensions = s.probing_rounds != 0 || s.node_propagation || s.pump_rounds != 0 || s.reliability != 0;
  return pos(s.int_tol) && s.int_tol < T(0.5) && pos(s.primal_tol) && pos(s.dual_tol) &&
         pos(s.pivot_tol) && pos(s.opt_tol) && nonneg(s.abs_gap) && nonneg(s.rel_gap) &&
         s.refactor_period >= 1 && s.max_nodes >= 1 && (!wants_extensions || s.extensions != nullptr);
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
  detail::BranchAndBound<T> bb(p, ws, settings, settings.extensions);
  return bb.run();
}

template Result<float> solve(const ProblemView<float>&, const WorkspaceView<float>&, const Settings<float>&) noexcept;
template Result<double> solve(const ProblemView<double>&, const WorkspaceView<double>&,
                              const Settings<double>&) noexcept;

}  // namespace eta::milp
