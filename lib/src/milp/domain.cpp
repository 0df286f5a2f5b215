// Bound propagation over the rows, at the nodes (Settings::node_propagation) and inside root
// probing (Settings::probing_rounds), which also adds implication rows between binaries.
// Opt-in stages: linked through extended_search<T>() only.
#include "search.hpp"

namespace eta::milp::detail {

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
bool BranchAndBound<T>::propagate_node() noexcept {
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

template <typename T>
bool BranchAndBound<T>::add_implication(ProblemView<T>& problem, Index y, T sign_y, Index x, T sign_x,
                                        T rhs, Index round_first_row) noexcept {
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
  const Entry<T> entries[2] = {Entry<T>{y, sign_y}, Entry<T>{x, sign_x}};
  (void)problem.add_row(Span<const Entry<T>>(entries, 2), -infinity<T>(), rhs);
  ++res_.cuts;
  return true;
}

template <typename T>
bool BranchAndBound<T>::probe_column(ProblemView<T>& problem, Index z, Index first) noexcept {
  const T cut_tol = T(1e-3);
  const auto binary = [&](Index j) { return p_.is_integer(j) && w_.root_lb[j] == T(0) && w_.root_ub[j] == T(1); };
  // Side 0 into lb_save/ub_save, side 1 stays in lb/ub.
  apply_bounds(-1);  // the root's
  w_.ub[z] = T(0);
  const bool ok0 = propagate();
  for (Index j = 0; j < n_; ++j) {
    w_.lb_save[j] = w_.lb[j];
    w_.ub_save[j] = w_.ub[j];
  }
  apply_bounds(-1);
  w_.lb[z] = T(1);
  const bool ok1 = propagate();
  if (!ok0 && !ok1) return false;
  if (!ok0 || !ok1) {
    w_.root_lb[z] = w_.root_ub[z] = ok0 ? T(0) : T(1);
    ++res_.probing_fixed;
    return true;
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
        if (xy + xz - T(1) > cut_tol) (void)add_implication(problem, y, T(1), z, T(1), T(1), first);
      } else if (v == 1 && one) {
        if (xz - xy > cut_tol) (void)add_implication(problem, y, T(-1), z, T(1), T(0), first);
      } else if (v == 0 && !one) {
        if (xy - xz > cut_tol) (void)add_implication(problem, y, T(1), z, T(-1), T(0), first);
      } else {
        if (T(1) - xy - xz > cut_tol) (void)add_implication(problem, y, T(-1), z, T(-1), T(-1), first);
      }
    }
  }
  return true;
}

template <typename T>
LpStatus BranchAndBound<T>::probe(ProblemView<T>& problem) noexcept {
  const auto binary = [&](Index j) { return p_.is_integer(j) && w_.root_lb[j] == T(0) && w_.root_ub[j] == T(1); };
  LpStatus st = LpStatus::Optimal;
  for (std::uint32_t round = 0; round < s_.probing_rounds; ++round) {
    const Index first = problem.rows();
    const std::uint32_t cuts_before = res_.cuts, fixed_before = res_.probing_fixed;
    for (Index z = 0; z < n_; ++z) {
      if (!binary(z)) continue;
      if (!probe_column(problem, z, first)) {
        apply_bounds(-1);
        return LpStatus::Infeasible;
      }
    }
    apply_bounds(-1);
    if (res_.cuts == cuts_before && res_.probing_fixed == fixed_before) break;
    for (Index i = m_; i < problem.rows(); ++i) {
      w_.lb[n_ + i] = problem.row_lo(i);
      w_.ub[n_ + i] = problem.row_hi(i);
    }
    if (problem.rows() != m_) {
      lp_.rows_added();
      m_ = problem.rows();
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

template bool BranchAndBound<float>::propagate() noexcept;
template bool BranchAndBound<float>::propagate_node() noexcept;
template bool BranchAndBound<float>::add_implication(ProblemView<float>&, Index, float, Index, float, float, Index) noexcept;
template bool BranchAndBound<float>::probe_column(ProblemView<float>&, Index, Index) noexcept;
template LpStatus BranchAndBound<float>::probe(ProblemView<float>&) noexcept;
template bool BranchAndBound<double>::propagate() noexcept;
template bool BranchAndBound<double>::propagate_node() noexcept;
template bool BranchAndBound<double>::add_implication(ProblemView<double>&, Index, double, Index, double, double, Index) noexcept;
template bool BranchAndBound<double>::probe_column(ProblemView<double>&, Index, Index) noexcept;
template LpStatus BranchAndBound<double>::probe(ProblemView<double>&) noexcept;

}  // namespace eta::milp::detail
