#include "lp_engine.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::milp::detail {
using eta::detail::abs_of;
using eta::detail::finite;

template <typename T>
LpEngine<T>::LpEngine(const ProblemView<T>& p, const WorkspaceView<T>& ws, const Settings<T>& settings,
                      Result<T>* counters) noexcept
    : p_(p), w_(ws), s_(settings), m_(p.rows()), n_(p.cols()), counters_(counters), factor_(p, ws),
      iteration_limit_(settings.max_iterations) {
  factor_.load_columns();
}

template <typename T>
T LpEngine<T>::nonbasic_value(std::uint32_t j) const noexcept {
  switch (w_.var_state[j]) {
    case kAtLower: return w_.lb[j];
    case kAtUpper: return w_.ub[j];
    default: return T(0);
  }
}

template <typename T>
void LpEngine<T>::set_nonbasic_at_bound(std::uint32_t j) noexcept {
  if (finite(w_.lb[j])) {
    w_.var_state[j] = kAtLower;
  } else if (finite(w_.ub[j])) {
    w_.var_state[j] = kAtUpper;
  } else {
    w_.var_state[j] = kAtZero;
  }
  w_.x[j] = nonbasic_value(j);
}

template <typename T>
void LpEngine<T>::set_slack_basis() noexcept {
  for (std::uint32_t j = 0; j < n_; ++j) {
    set_nonbasic_at_bound(j);
    w_.pos[j] = kNoIndex;
  }
  for (Index i = 0; i < m_; ++i) {
    w_.head[i] = static_cast<Index>(n_ + i);
    w_.var_state[n_ + i] = kBasic;
  }
  stale_ = true;  // factorize before use
  duals_fresh_ = false;
}

template <typename T>
void LpEngine<T>::sync_nonbasic() noexcept {
  for (std::uint32_t j = 0; j < nvars(); ++j) {
    const std::uint8_t st = w_.var_state[j];
    if (st == kBasic) continue;
    const bool keep = (st == kAtLower && finite(w_.lb[j])) || (st == kAtUpper && finite(w_.ub[j])) ||
                      (st == kAtZero && !finite(w_.lb[j]) && !finite(w_.ub[j]));
    if (keep) {
      w_.x[j] = nonbasic_value(j);
    } else if (st == kAtUpper && finite(w_.lb[j]) && !finite(w_.ub[j])) {
      w_.var_state[j] = kAtLower;
      w_.x[j] = w_.lb[j];
    } else {
      set_nonbasic_at_bound(j);
    }
  }
}

template <typename T>
T LpEngine<T>::infeasibility(std::uint32_t j) const noexcept {
  const T v = w_.x[j];
  if (v < w_.lb[j] - s_.primal_tol) return w_.lb[j] - v;
  if (v > w_.ub[j] + s_.primal_tol) return w_.ub[j] - v;
  return T(0);
}

/// Basis updates after which a dual-simplex infeasibility proof is re-checked on a fresh
/// inverse (fewer: the product of so few eliminations is accurate enough to trust).
constexpr std::uint32_t kConfirmAfter = 16;

template <typename T>
bool LpEngine<T>::refactor() noexcept {
  const FactorStatus st = factor_.factor(w_.head, s_.pivot_tol);
  ++counters_->refactorizations;  // the pool's peak is read once, when the solve finishes
  if (st == FactorStatus::Full) factor_full_ = true;
  stale_ = st != FactorStatus::Ok;
  updates_ = 0;
  return !stale_;
}

template <typename T>
void LpEngine<T>::compute_primal() noexcept {
  const std::uint32_t m = m_;
  T* rhs = w_.work_col;
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t j = n_ + i;
    T acc = w_.var_state[j] == kBasic ? T(0) : w_.x[j];
    for (std::uint32_t e = p_.row_begin(static_cast<Index>(i)); e < p_.row_end(static_cast<Index>(i)); ++e) {
      const Index c = p_.entry_col(e);
      if (w_.var_state[c] != kBasic) acc -= p_.entry_value(e) * w_.x[c];
    }
    rhs[i] = acc;
  }
  factor_.ftran(rhs, rhs);
  for (std::uint32_t k = 0; k < m; ++k) w_.x[w_.head[k]] = rhs[k];
}

template <typename T>
void LpEngine<T>::compute_duals(bool phase1) noexcept {
  const std::uint32_t m = m_;
  T* y = w_.work_y;
  for (std::uint32_t k = 0; k < m; ++k) {
    const std::uint32_t j = w_.head[k];
    if (phase1) {
      const T inf = infeasibility(j);
      y[k] = inf > T(0) ? T(-1) : (inf < T(0) ? T(1) : T(0));
    } else {
      y[k] = j < n_ ? w_.c[j] : T(0);  // logicals cost nothing
    }
  }
  factor_.btran(y, y);
  for (std::uint32_t j = 0; j < n_; ++j) w_.d[j] = phase1 ? T(0) : w_.c[j];
  for (std::uint32_t i = 0; i < m; ++i) {
    const T yi = y[i];
    w_.d[n_ + i] = yi;
    if (yi == T(0)) continue;
    for (std::uint32_t e = p_.row_begin(static_cast<Index>(i)); e < p_.row_end(static_cast<Index>(i)); ++e) {
      w_.d[p_.entry_col(e)] -= yi * p_.entry_value(e);
    }
  }
  for (std::uint32_t k = 0; k < m; ++k) w_.d[w_.head[k]] = T(0);
  duals_fresh_ = !phase1;
}

template <typename T>
void LpEngine<T>::ftran(std::uint32_t q, T* out) noexcept {
  factor_.ftran_column(q, out);
}

template <typename T>
void LpEngine<T>::pivot_row(std::uint32_t r) noexcept {
  // rho = row r of B^-1 (by row; the logicals' entries of the pivot row are -rho, alpha_at),
  // then the columns' entries rho'A over the rows where rho is nonzero. Entries of basic
  // columns are left as computed: nothing reads them.
  T* const rho = w_.work_y;
  Index* const rows = w_.row_count;
  const std::uint32_t nr = factor_.btran_unit(r, rho, rows);
  for (std::uint32_t j = 0; j < n_; ++j) w_.alpha_row[j] = T(0);
  for (std::uint32_t t = 0; t < nr; ++t) {
    const Index i = rows[t];
    const T ri = rho[i];
    for (std::uint32_t e = p_.row_begin(i); e < p_.row_end(i); ++e) {
      w_.alpha_row[p_.entry_col(e)] += ri * p_.entry_value(e);
    }
  }
  // The nonbasic variables with a nonzero entry (the dual ratio test and the reduced-cost
  // update need no others).
  Index* const list = w_.pattern;
  std::uint32_t count = 0;
  for (std::uint32_t j = 0; j < n_; ++j) {
    if (w_.alpha_row[j] != T(0) && w_.var_state[j] != kBasic) list[count++] = static_cast<Index>(j);
  }
  for (std::uint32_t t = 0; t < nr; ++t) {
    if (w_.var_state[n_ + rows[t]] != kBasic) list[count++] = static_cast<Index>(n_ + rows[t]);
  }
  row_nnz_ = count;
}

template <typename T>
void LpEngine<T>::set_basic(std::uint32_t r, std::uint32_t entering, std::uint32_t leaving) noexcept {
  if (leaving < n_) w_.pos[leaving] = kNoIndex;
  if (entering < n_) w_.pos[entering] = static_cast<Index>(r);
  w_.var_state[entering] = kBasic;
  w_.head[r] = static_cast<Index>(entering);
}

template <typename T>
void LpEngine<T>::update_basis(std::uint32_t r, const T* alpha) noexcept {
  if (!factor_.update(r, alpha)) stale_ = true;  // no room: re-factorize before the next solve
  ++updates_;
}

template <typename T>
T LpEngine<T>::objective() const noexcept {
  T z = T(0);
  for (std::uint32_t j = 0; j < n_; ++j) z += w_.c[j] * w_.x[j];
  return z;
}

// Anti-degeneracy: widen the bounds of the basic variables by small, deterministic,
// index-dependent amounts, so that ties between ratios disappear.
template <typename T>
void LpEngine<T>::perturb_bounds(std::uint32_t round) noexcept {
  if (round == 0) {  // the logicals' true bounds are the problem's row bounds
    for (std::uint32_t j = 0; j < n_; ++j) {
      w_.lb_save[j] = w_.lb[j];
      w_.ub_save[j] = w_.ub[j];
    }
  }
  const T base = T(100) * s_.primal_tol * static_cast<T>(round + 1);
  for (std::uint32_t k = 0; k < m_; ++k) {
    const std::uint32_t j = w_.head[k];
    std::uint32_t h = (j + 1u) * 2654435761u;
    h ^= h >> 13;
    const T u = T(1) + static_cast<T>(h % 1024u) / T(1024);
    if (finite(w_.lb[j])) w_.lb[j] -= base * u * (T(1) + abs_of(true_lb(j)));
    if (finite(w_.ub[j])) w_.ub[j] += base * u * (T(1) + abs_of(true_ub(j)));
  }
}

template <typename T>
void LpEngine<T>::restore_bounds() noexcept {
  for (std::uint32_t j = 0; j < nvars(); ++j) {
    w_.lb[j] = true_lb(j);
    w_.ub[j] = true_ub(j);
    if (w_.var_state[j] != kBasic) w_.x[j] = nonbasic_value(j);
  }
  compute_primal();
}

template <typename T>
T LpEngine<T>::primal_ratio(std::uint32_t j, T delta, bool phase1, T slack, bool* to_upper) const noexcept {
  // Step after which basic j (moving by delta per unit step) reaches the bound that stops it:
  // its violated bound in phase 1 (exact), else the bound it moves towards (relaxed by slack).
  const T v = w_.x[j];
  *to_upper = false;
  if (delta < 0) {
    if (phase1 && v > w_.ub[j] + s_.primal_tol) {
      *to_upper = true;
      return (v - w_.ub[j]) / -delta;
    }
    if (!(v < w_.lb[j] - s_.primal_tol) && finite(w_.lb[j])) return (v - w_.lb[j] + slack) / -delta;
  } else {
    if (phase1 && v < w_.lb[j] - s_.primal_tol) return (w_.lb[j] - v) / delta;
    if (!(v > w_.ub[j] + s_.primal_tol) && finite(w_.ub[j])) {
      *to_upper = true;
      return (w_.ub[j] - v + slack) / delta;
    }
  }
  return infinity<T>();
}

template <typename T>
T LpEngine<T>::dual_pivot(std::uint32_t j, bool below) const noexcept {
  // |alpha_rj| if x_j may enter and move x_leaving towards its violated bound, else 0.
  const std::uint8_t st = w_.var_state[j];
  if (st == kBasic || !(w_.lb[j] < w_.ub[j])) return T(0);
  const T a = below ? alpha_at(j) : -alpha_at(j);
  const bool ok = ((st == kAtLower || st == kAtZero) && a < -s_.pivot_tol) ||
                  ((st == kAtUpper || st == kAtZero) && a > s_.pivot_tol);
  return ok ? abs_of(a) : T(0);
}

template <typename T>
std::uint32_t LpEngine<T>::primal_entering(bool bland, T* dir) const noexcept {
  std::uint32_t q = nvars();
  T best = T(0);
  for (std::uint32_t j = 0; j < nvars(); ++j) {
    const std::uint8_t st = w_.var_state[j];
    if (st == kBasic || !(w_.lb[j] < w_.ub[j])) continue;
    const T dj = w_.d[j];
    T dj_dir = T(0);
    if ((st == kAtLower || st == kAtZero) && dj < -s_.dual_tol) dj_dir = T(1);
    if ((st == kAtUpper || st == kAtZero) && dj > s_.dual_tol) dj_dir = T(-1);
    if (dj_dir == T(0)) continue;
    if (abs_of(dj) > best) {
      best = abs_of(dj);
      q = j;
      *dir = dj_dir;
      if (bland) break;
    }
  }
  return q;
}

template <typename T>
std::uint32_t LpEngine<T>::primal_leaving(const T* alpha, T dir, bool phase1, bool bland, T* t, bool* to_upper) const noexcept {
  const std::uint32_t m = m_;
  // Harris two-pass ratio test on x_B(t) = x_B - dir * t * alpha. Pivots below pivot_tol
  // relative to the column's largest entry are never taken.
  T amax = T(1);
  for (std::uint32_t k = 0; k < m; ++k) amax = abs_of(alpha[k]) > amax ? abs_of(alpha[k]) : amax;
  const T ptol = s_.pivot_tol * amax;
  T tmax = infinity<T>();
  bool up = false;
  for (std::uint32_t k = 0; k < m; ++k) {
    if (abs_of(alpha[k]) <= ptol) continue;
    const T lim = primal_ratio(w_.head[k], -dir * alpha[k], phase1, s_.primal_tol, &up);
    if (lim < tmax) tmax = lim;
  }
  std::uint32_t r = m;
  T best_piv = T(0);
  if (tmax < infinity<T>()) {
    for (std::uint32_t k = 0; k < m; ++k) {
      const T a = alpha[k];
      if (abs_of(a) <= ptol) continue;
      const std::uint32_t j = w_.head[k];
      const T ratio = primal_ratio(j, -dir * a, phase1, T(0), &up);
      if (!(ratio <= tmax)) continue;
      // Harris: the largest pivot among the near-minimal ratios. Bland (anti-cycling): the
      // exact minimum ratio, ties to the smallest variable index.
      const bool better = bland ? (r == m || ratio < *t || (ratio <= *t && j < w_.head[r])) : abs_of(a) > best_piv;
      if (better) {
        best_piv = abs_of(a);
        r = k;
        *t = ratio < T(0) ? T(0) : ratio;
        *to_upper = up;
      }
    }
  }
  return r;
}

template <typename T>
LpStatus LpEngine<T>::solve_primal() noexcept {
  const std::uint32_t m = m_;
  const std::uint32_t lp_cap = 50u * (nvars() + 20u);
  std::uint32_t lp_iters = 0;
  std::uint32_t degenerate = 0;
  std::uint32_t perturbations = 0;
  bool perturbed = false;
  bool retried_refactor = false;
  if (!refactor()) {
    set_slack_basis();
    if (!refactor()) return LpStatus::Numerical;
  }
  compute_primal();
  T* alpha = w_.work_col;
  for (;;) {
    if (!budget_left()) {
      if (perturbed) restore_bounds();
      return LpStatus::IterationLimit;
    }
    if (++lp_iters > lp_cap) {
      if (perturbed) restore_bounds();
      return LpStatus::Numerical;
    }
    if (needs_refactor()) {
      if (!refactor()) {
        if (perturbed) restore_bounds();
        return LpStatus::Numerical;
      }
      compute_primal();
    }
    if (degenerate > 20 && perturbations < 3) {
      perturb_bounds(perturbed ? perturbations : 0);
      perturbed = true;
      ++perturbations;
      degenerate = 0;
    }
    bool phase1 = false;
    for (std::uint32_t k = 0; k < m && !phase1; ++k) phase1 = infeasibility(w_.head[k]) != T(0);
    compute_duals(phase1);

    // Pricing: Dantzig, with Bland's smallest index after a run of degenerate pivots.
    const bool bland = degenerate > 30;
    T dir = T(0);
    const std::uint32_t q = primal_entering(bland, &dir);
    if (q == nvars()) {
      if (updates_ > 0 && !retried_refactor) {  // confirm on values recomputed from the inverse
        retried_refactor = true;
        compute_primal();
        continue;
      }
      if (perturbed) {
        // Back to the true bounds. An optimal basis stays dual feasible: the dual simplex
        // removes what the perturbation left of primal infeasibility.
        restore_bounds();
        perturbed = false;
        degenerate = 0;
        if (!phase1) {
          const LpStatus st = solve_dual(infinity<T>());
          return st == LpStatus::NeedPrimal ? LpStatus::Numerical : st;
        }
        continue;
      }
      return phase1 ? LpStatus::Infeasible : LpStatus::Optimal;
    }
    retried_refactor = false;
    ftran(q, alpha);

    T t = infinity<T>();
    bool to_upper = false;
    const std::uint32_t r = primal_leaving(alpha, dir, phase1, bland, &t, &to_upper);
    const T range = w_.ub[q] - w_.lb[q];
    const bool flip = finite(range) && range <= t;
    if (!flip && r == m) {
      if (perturbed) restore_bounds();
      return phase1 ? LpStatus::Numerical : LpStatus::Unbounded;
    }
    if (flip) t = range;
    degenerate = t <= s_.primal_tol ? degenerate + 1 : 0;

    primal_step(q, dir, t, flip ? m : r, to_upper, alpha);
  }
}

template <typename T>
void LpEngine<T>::primal_step(std::uint32_t q, T dir, T t, std::uint32_t r, bool to_upper, const T* alpha) noexcept {
  w_.x[q] += dir * t;
  if (t != T(0)) {
    for (std::uint32_t k = 0; k < m_; ++k) w_.x[w_.head[k]] -= dir * t * alpha[k];
  }
  ++counters_->iterations;
  if (r == m_) {  // a bound flip: q goes to its other bound, the basis stays
    w_.var_state[q] = dir > 0 ? kAtUpper : kAtLower;
    w_.x[q] = nonbasic_value(q);
    return;
  }
  const std::uint32_t leaving = w_.head[r];
  w_.var_state[leaving] = to_upper ? kAtUpper : kAtLower;
  w_.x[leaving] = nonbasic_value(leaving);
  set_basic(r, q, leaving);
  update_basis(r, alpha);
  duals_fresh_ = false;  // the primal simplex recomputes d each iteration instead of updating it
}

template <typename T>
bool LpEngine<T>::make_dual_feasible() noexcept {
  bool flipped = false;
  for (std::uint32_t j = 0; j < nvars(); ++j) {
    const std::uint8_t st = w_.var_state[j];
    if (st == kBasic || !(w_.lb[j] < w_.ub[j])) continue;
    const T dj = w_.d[j];
    const bool want_upper = dj < -s_.dual_tol;
    const bool want_lower = dj > s_.dual_tol;
    if (want_upper && st != kAtUpper) {
      if (!finite(w_.ub[j])) return false;
      w_.var_state[j] = kAtUpper;
      flipped = true;
    } else if (want_lower && st != kAtLower) {
      if (!finite(w_.lb[j])) return false;
      w_.var_state[j] = kAtLower;
      flipped = true;
    }
    if (flipped) w_.x[j] = nonbasic_value(j);
  }
  if (flipped) compute_primal();
  return true;
}

template <typename T>
bool LpEngine<T>::restart_dual(bool fresh_factor) noexcept {
  if (fresh_factor && !refactor()) return false;
  compute_primal();
  compute_duals(false);
  return make_dual_feasible();
}

template <typename T>
std::uint32_t LpEngine<T>::dual_leaving_row() const noexcept {
  std::uint32_t r = m_;
  T worst = T(0);
  for (std::uint32_t k = 0; k < m_; ++k) {
    const T inf = abs_of(infeasibility(w_.head[k]));
    if (inf > worst) {
      worst = inf;
      r = k;
    }
  }
  return r;
}

template <typename T>
std::uint32_t LpEngine<T>::dual_entering(bool below) const noexcept {
  const Index* const row_list = w_.pattern;
  // Eligible entering variables move x_leaving towards its violated bound.
  T tmax = infinity<T>();
  for (std::uint32_t t = 0; t < row_nnz_; ++t) {
    const std::uint32_t j = row_list[t];
    const T a = dual_pivot(j, below);
    if (a == T(0)) continue;
    const T lim = (abs_of(w_.d[j]) + s_.dual_tol) / a;
    if (lim < tmax) tmax = lim;
  }
  if (!(tmax < infinity<T>())) return nvars();
  std::uint32_t q = nvars();
  T best_piv = T(0);
  for (std::uint32_t t = 0; t < row_nnz_; ++t) {
    const std::uint32_t j = row_list[t];
    const T a = dual_pivot(j, below);
    if (a == T(0)) continue;
    if (abs_of(w_.d[j]) / a <= tmax && a > best_piv) {
      best_piv = a;
      q = j;
    }
  }
  return q;
}

template <typename T>
void LpEngine<T>::dual_pivot_step(std::uint32_t r, std::uint32_t q, bool below, const T* alpha, T arq) noexcept {
  const std::uint32_t leaving = w_.head[r];
  const T target = below ? w_.lb[leaving] : w_.ub[leaving];
  const Index* const row_list = w_.pattern;
  // Dual step: keep reduced costs of the right sign (wrong-signed within tolerance count as 0).
  T dq = w_.d[q];
  const std::uint8_t stq = w_.var_state[q];
  if ((stq == kAtLower && dq < 0) || (stq == kAtUpper && dq > 0) || stq == kAtZero) dq = T(0);
  const T theta = dq / arq;
  for (std::uint32_t t = 0; t < row_nnz_; ++t) w_.d[row_list[t]] -= theta * alpha_at(row_list[t]);  // all nonbasic
  w_.d[q] = T(0);
  w_.d[leaving] = -theta;
  // Primal step: the entering variable moves so that x_leaving lands on its bound.
  const T step = (w_.x[leaving] - target) / alpha[r];
  w_.x[q] += step;
  for (std::uint32_t k = 0; k < m_; ++k) {
    if (alpha[k] != T(0)) w_.x[w_.head[k]] -= step * alpha[k];
  }
  w_.var_state[leaving] = below ? kAtLower : kAtUpper;
  w_.x[leaving] = target;
  set_basic(r, q, leaving);
  update_basis(r, alpha);
  ++counters_->iterations;
}

template <typename T>
LpStatus LpEngine<T>::solve_dual(T cutoff, std::uint32_t max_pivots) noexcept {
  const std::uint32_t m = m_;
  const std::uint32_t lp_cap = 50u * (nvars() + 20u);
  std::uint32_t lp_iters = 0;
  bool retried_refactor = false;
  // A warm start keeps the inverse and the reduced costs of the previous solve: only bounds
  // changed since, and reduced costs do not depend on bounds.
  if (needs_refactor() && !refactor()) return LpStatus::NeedPrimal;
  compute_primal();
  if (!duals_fresh_) compute_duals(false);
  if (!make_dual_feasible()) return LpStatus::NeedPrimal;
  T* alpha = w_.work_col;
  for (;;) {
    if (!budget_left()) return LpStatus::IterationLimit;
    if (++lp_iters > lp_cap) return LpStatus::Numerical;
    if (needs_refactor() && !restart_dual(true)) return LpStatus::NeedPrimal;
    // Leaving row: the largest bound violation.
    const std::uint32_t r = dual_leaving_row();
    if (r == m) {
      // Confirm on values recomputed from the inverse (the incremental updates drift).
      if (updates_ > 0 && !retried_refactor) {
        retried_refactor = true;
        if (!restart_dual(false)) return LpStatus::NeedPrimal;
        continue;
      }
      return LpStatus::Optimal;
    }
    retried_refactor = false;
    if (objective() > cutoff) return LpStatus::Cutoff;
    if (lp_iters > max_pivots) return LpStatus::PivotCap;
    const bool below = infeasibility(w_.head[r]) > T(0);
    pivot_row(r);
    const std::uint32_t q = dual_entering(below);
    if (q == nvars()) {
      if (updates_ >= kConfirmAfter) {  // confirm primal infeasibility on a fresh inverse
        if (!restart_dual(true)) return LpStatus::NeedPrimal;
        continue;
      }
      return LpStatus::Infeasible;
    }
    ftran(q, alpha);
    const T arq = alpha_at(q);
    const T diff = abs_of(alpha[r] - arq);
    if (diff > T(1e-3) * (T(1) + abs_of(arq)) || abs_of(alpha[r]) <= s_.pivot_tol) {
      if (updates_ == 0) return LpStatus::Numerical;
      ++counters_->forced_refactorizations;
      if (!restart_dual(true)) return LpStatus::NeedPrimal;
      continue;
    }
    dual_pivot_step(r, q, below, alpha, arq);
  }
}

template class LpEngine<float>;
template class LpEngine<double>;

}  // namespace eta::milp::detail
