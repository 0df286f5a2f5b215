#include "basis_factor.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::milp::detail {
using eta::detail::abs_of;

template <typename T>
BasisFactor<T>::BasisFactor(const ProblemView<T>& p, const WorkspaceView<T>& w) noexcept
    : p_(p), w_(w), m_(p.rows()), n_(p.cols()) {}

template <typename T>
void BasisFactor<T>::load_columns() noexcept {
  // Counting sort of the row-stored entries by column; rows stay in ascending order.
  std::uint32_t* start = w_.col_start;
  for (std::uint32_t j = 0; j <= n_; ++j) start[j] = 0;
  for (std::uint32_t e = 0; e < p_.nnz(); ++e) ++start[p_.entry_col(e) + 1u];
  for (std::uint32_t j = 0; j < n_; ++j) start[j + 1] += start[j];
  for (Index i = 0; i < m_; ++i) {
    for (std::uint32_t e = p_.row_begin(i); e < p_.row_end(i); ++e) {
      const std::uint32_t at = start[p_.entry_col(e)]++;
      w_.col_row[at] = i;
      w_.col_entry[at] = static_cast<Index>(e);
    }
  }
  for (std::uint32_t j = n_; j > 0; --j) start[j] = start[j - 1];
  start[0] = 0;
}

template <typename T>
bool BasisFactor<T>::push(Index idx, T val) noexcept {
  if (used_ >= w_.max_factor_nnz) return false;  // max_factor_nnz <= kMaxFactorNnz: indices fit
  w_.pool_index[used_] = idx;
  w_.pool_value[used_] = val;
  ++used_;
  if (used_ > peak_) peak_ = used_;
  return true;
}

template <typename T>
bool BasisFactor<T>::split_basis(const Index* head) noexcept {
  const std::uint32_t m = m_;
  for (std::uint32_t i = 0; i < m; ++i) {
    w_.row_pos[i] = kNoIndex;
    w_.row_step[i] = kNoIndex;
    w_.row_count[i] = 0;
    w_.mark[i] = 0;
    w_.fwork[i] = T(0);
    w_.bwork[i] = T(0);  // zero between solves (btran_unit clears what it used)
  }
  for (std::uint32_t j = 0; j < n_; ++j) w_.col_step[j] = kNoIndex;
  // Logicals cover their rows; the structural columns form the kernel.
  std::uint32_t s = 0;
  for (std::uint32_t k = 0; k < m; ++k) {
    const std::uint32_t j = head[k];
    if (j >= n_) {
      const std::uint32_t i = j - n_;
      if (w_.row_pos[i] != kNoIndex) return false;  // a logical twice
      w_.row_pos[i] = static_cast<Index>(k);
      w_.pos_info[k] = static_cast<Index>(i);
    } else {
      w_.step_pos[s] = static_cast<Index>(k);
      w_.step_col[s] = static_cast<Index>(j);
      ++s;
    }
  }
  steps_ = s;
  return true;
}

template <typename T>
void BasisFactor<T>::order_kernel() noexcept {
  const std::uint32_t s = steps_;
  // Kernel nonzeros per column (in `pattern`, scratch here) and per row.
  for (std::uint32_t t = 0; t < s; ++t) {
    const std::uint32_t j = w_.step_col[t];
    std::uint32_t count = 0;
    for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
      const Index i = w_.col_row[e];
      if (w_.row_pos[i] != kNoIndex) continue;
      ++w_.row_count[i];
      ++count;
    }
    w_.pattern[t] = static_cast<Index>(count);
  }
  // Columns in ascending order of their counts (stable: ties keep basis order). Singletons
  // come first and cause no fill.
  for (std::uint32_t t = 1; t < s; ++t) {
    const Index key = w_.pattern[t];
    const Index sp = w_.step_pos[t];
    const Index sc = w_.step_col[t];
    std::uint32_t u = t;
    for (; u > 0 && w_.pattern[u - 1] > key; --u) {
      w_.pattern[u] = w_.pattern[u - 1];
      w_.step_pos[u] = w_.step_pos[u - 1];
      w_.step_col[u] = w_.step_col[u - 1];
    }
    w_.pattern[u] = key;
    w_.step_pos[u] = sp;
    w_.step_col[u] = sc;
  }
  for (std::uint32_t t = 0; t < s; ++t) {
    w_.col_step[w_.step_col[t]] = static_cast<Index>(t);
    w_.pos_info[w_.step_pos[t]] = static_cast<Index>(kKernelBit | t);
  }
}

template <typename T>
std::uint32_t BasisFactor<T>::load_reduced_column(std::uint32_t t, T* cmax) noexcept {
  // Column t, scattered, then reduced by the L columns before it (left-looking).
  const std::uint32_t j = w_.step_col[t];
  std::uint32_t np = 0;
  *cmax = T(0);
  std::uint32_t first = t;  // the earliest step whose pivot row the column touches: L columns
                            // before it cannot reach the column (they only fill later rows)
  for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
    const Index i = w_.col_row[e];
    if (w_.row_pos[i] != kNoIndex) continue;
    w_.fwork[i] = col_value(e);
    w_.mark[i] = 1;
    w_.pattern[np++] = i;
    if (abs_of(col_value(e)) > *cmax) *cmax = abs_of(col_value(e));
    if (w_.row_step[i] < first) first = w_.row_step[i];
  }
  for (std::uint32_t u = first; u < t; ++u) {
    const T v = w_.fwork[w_.step_row[u]];
    if (v == T(0)) continue;
    for (std::uint32_t f = w_.step_begin[2 * u + 1]; f < w_.step_begin[2 * u + 2]; ++f) {
      const Index i = w_.pool_index[f];
      if (w_.mark[i] == 0) {
        w_.mark[i] = 1;
        w_.pattern[np++] = i;
      }
      w_.fwork[i] -= w_.pool_value[f] * v;
    }
  }
  return np;
}

template <typename T>
Index BasisFactor<T>::choose_pivot_row(std::uint32_t np, T cmax, T tol) const noexcept {
  // Threshold pivoting, Markowitz choice: the sparsest row among the large-enough entries.
  T amax = T(0);
  for (std::uint32_t q = 0; q < np; ++q) {
    const Index i = w_.pattern[q];
    if (w_.row_step[i] == kNoIndex && abs_of(w_.fwork[i]) > amax) amax = abs_of(w_.fwork[i]);
  }
  Index pr = kNoIndex;
  if (amax > tol * (cmax > T(1) ? cmax : T(1))) {
    const T threshold = kPivotThreshold * amax;
    for (std::uint32_t q = 0; q < np; ++q) {
      const Index i = w_.pattern[q];
      if (w_.row_step[i] != kNoIndex) continue;
      const T a = abs_of(w_.fwork[i]);
      if (a < threshold) continue;
      const bool better = pr == kNoIndex || w_.row_count[i] < w_.row_count[pr] ||
                          (w_.row_count[i] == w_.row_count[pr] && (a > abs_of(w_.fwork[pr]) ||
                                                                   (a == abs_of(w_.fwork[pr]) && i < pr)));
      if (better) pr = i;
    }
  }
  return pr;
}

template <typename T>
FactorStatus BasisFactor<T>::store_step(std::uint32_t t, Index pr, std::uint32_t np) noexcept {
  FactorStatus status = FactorStatus::Ok;
  // U: the entries in rows pivoted before; L: the others, divided by the pivot.
  w_.step_begin[2 * t] = static_cast<FactorIndex>(used_);
  for (std::uint32_t q = 0; q < np && status == FactorStatus::Ok; ++q) {
    const Index i = w_.pattern[q];
    if (w_.row_step[i] != kNoIndex && w_.fwork[i] != T(0) && !push(w_.row_step[i], w_.fwork[i])) {
      status = FactorStatus::Full;
    }
  }
  w_.step_begin[2 * t + 1] = static_cast<FactorIndex>(used_);
  const T piv = w_.fwork[pr];
  w_.step_diag[t] = piv;
  w_.row_step[pr] = static_cast<Index>(t);
  w_.step_row[t] = static_cast<Index>(pr);
  for (std::uint32_t q = 0; q < np && status == FactorStatus::Ok; ++q) {
    const Index i = w_.pattern[q];
    if (w_.row_step[i] == kNoIndex && w_.fwork[i] != T(0) && !push(i, w_.fwork[i] / piv)) {
      status = FactorStatus::Full;
    }
  }
  w_.step_begin[2 * t + 2] = static_cast<FactorIndex>(used_);
  return status;
}

template <typename T>
FactorStatus BasisFactor<T>::factor(const Index* head, T tol) noexcept {
  etas_ = 0;
  used_ = 0;
  steps_ = 0;
  if (!split_basis(head)) return FactorStatus::Singular;
  order_kernel();
  FactorStatus status = FactorStatus::Ok;
  for (std::uint32_t t = 0; t < steps_ && status == FactorStatus::Ok; ++t) {
    T cmax = T(0);
    const std::uint32_t np = load_reduced_column(t, &cmax);
    const Index pr = choose_pivot_row(np, cmax, tol);
    status = pr == kNoIndex ? FactorStatus::Singular : store_step(t, pr, np);
    for (std::uint32_t q = 0; q < np; ++q) {
      w_.fwork[w_.pattern[q]] = T(0);
      w_.mark[w_.pattern[q]] = 0;
    }
  }
  if (status != FactorStatus::Ok) {
    steps_ = 0;
    used_ = 0;
    return status;
  }
  w_.eta_begin[0] = static_cast<FactorIndex>(used_);
  return FactorStatus::Ok;
}

template <typename T>
void BasisFactor<T>::apply_etas(T* out) const noexcept {
  for (std::uint32_t e = 0; e < etas_; ++e) {
    const std::uint32_t r = w_.eta_pos[e];
    const T vr = out[r] / w_.eta_pivot[e];
    out[r] = vr;
    if (vr == T(0)) continue;
    for (std::uint32_t f = w_.eta_begin[e]; f < w_.eta_begin[e + 1]; ++f) {
      out[w_.pool_index[f]] -= w_.pool_value[f] * vr;
    }
  }
}

template <typename T>
void BasisFactor<T>::ftran_work(T* out) noexcept {
  T* const b = w_.fwork;
  // Logical positions (out already holds -b_i there): a_p(i) = (A_i,S a_S) - b_i.
  // L z = b (by columns, skipping zeros), then U a = z (by columns, backwards).
  for (std::uint32_t t = 0; t < steps_; ++t) {
    const T v = b[w_.step_row[t]];
    if (v == T(0)) continue;
    for (std::uint32_t f = w_.step_begin[2 * t + 1]; f < w_.step_begin[2 * t + 2]; ++f) {
      b[w_.pool_index[f]] -= w_.pool_value[f] * v;
    }
  }
  for (std::uint32_t t = steps_; t-- > 0;) {
    const T xt = b[w_.step_row[t]] / w_.step_diag[t];
    out[w_.step_pos[t]] = xt;
    if (xt == T(0)) continue;
    for (std::uint32_t f = w_.step_begin[2 * t]; f < w_.step_begin[2 * t + 1]; ++f) {
      b[w_.step_row[w_.pool_index[f]]] -= w_.pool_value[f] * xt;
    }
    const std::uint32_t j = w_.step_col[t];
    for (std::uint32_t e = w_.col_start[j]; e < w_.col_start[j + 1]; ++e) {
      const Index p = w_.row_pos[w_.col_row[e]];
      if (p != kNoIndex) out[p] += col_value(e) * xt;
    }
  }
  apply_etas(out);
}

template <typename T>
void BasisFactor<T>::ftran(const T* rhs, T* out) noexcept {
  for (std::uint32_t i = 0; i < m_; ++i) w_.fwork[i] = rhs[i];
  for (std::uint32_t i = 0; i < m_; ++i) {  // from fwork: out may be rhs
    if (w_.row_pos[i] != kNoIndex) out[w_.row_pos[i]] = -w_.fwork[i];
  }
  ftran_work(out);
}

template <typename T>
void BasisFactor<T>::ftran_column(std::uint32_t q, T* out) noexcept {
  // The kernel rows of the column into fwork, minus its logical rows into out.
  for (std::uint32_t i = 0; i < m_; ++i) {
    w_.fwork[i] = T(0);
    out[i] = T(0);
  }
  const auto put = [&](Index i, T v) {
    if (w_.row_pos[i] != kNoIndex) {
      out[w_.row_pos[i]] = -v;
    } else {
      w_.fwork[i] = v;
    }
  };
  if (q < n_) {
    for (std::uint32_t e = w_.col_start[q]; e < w_.col_start[q + 1]; ++e) put(w_.col_row[e], col_value(e));
  } else {
    put(static_cast<Index>(q - n_), T(-1));
  }
  ftran_work(out);
}

template <typename T>
void BasisFactor<T>::btran_updates() noexcept {
  T* const c = w_.bwork;
  for (std::uint32_t e = etas_; e-- > 0;) {
    const std::uint32_t r = w_.eta_pos[e];
    T acc = c[r];
    for (std::uint32_t f = w_.eta_begin[e]; f < w_.eta_begin[e + 1]; ++f) {
      acc -= w_.pool_value[f] * c[w_.pool_index[f]];
    }
    c[r] = acc / w_.eta_pivot[e];
  }
}

template <typename T>
void BasisFactor<T>::btran_kernel(T* y, Index* rows, std::uint32_t* count) noexcept {
  T* const g = w_.fwork;
  for (std::uint32_t t = 0; t < steps_; ++t) {
    T acc = g[t];
    for (std::uint32_t f = w_.step_begin[2 * t]; f < w_.step_begin[2 * t + 1]; ++f) {
      acc -= w_.pool_value[f] * g[w_.pool_index[f]];
    }
    g[t] = acc / w_.step_diag[t];
  }
  for (std::uint32_t t = steps_; t-- > 0;) {
    T acc = g[t];
    for (std::uint32_t f = w_.step_begin[2 * t + 1]; f < w_.step_begin[2 * t + 2]; ++f) {
      acc -= w_.pool_value[f] * y[w_.pool_index[f]];
    }
    y[w_.step_row[t]] = acc;
    if (rows != nullptr && acc != T(0)) rows[(*count)++] = w_.step_row[t];
  }
}

// B'y = c: logical rows -y_i = c_p(i); kernel K'y_K = c_S - A_LS'y_L (by the rows of the
// nonzero y_i), solved by btran_kernel.
template <typename T>
void BasisFactor<T>::btran(const T* c, T* y) noexcept {
  const std::uint32_t m = m_;
  T* const b = w_.bwork;
  for (std::uint32_t k = 0; k < m; ++k) b[k] = c[k];
  btran_updates();
  T* const g = w_.fwork;
  for (std::uint32_t t = 0; t < steps_; ++t) g[t] = b[w_.step_pos[t]];
  for (std::uint32_t i = 0; i < m; ++i) {
    if (w_.row_pos[i] == kNoIndex) continue;
    const T yi = -b[w_.row_pos[i]];
    y[i] = yi;
    if (yi == T(0)) continue;
    for (std::uint32_t e = p_.row_begin(static_cast<Index>(i)); e < p_.row_end(static_cast<Index>(i)); ++e) {
      const Index t = w_.col_step[p_.entry_col(e)];
      if (t != kNoIndex) g[t] -= p_.entry_value(e) * yi;
    }
  }
  btran_kernel(y, nullptr, nullptr);
  for (std::uint32_t k = 0; k < m; ++k) b[k] = T(0);
}

template <typename T>
std::uint32_t BasisFactor<T>::btran_unit(std::uint32_t r, T* y, Index* rows) noexcept {
  const std::uint32_t m = m_;
  for (std::uint32_t i = 0; i < m; ++i) y[i] = T(0);
  T* const b = w_.bwork;  // zero on entry
  b[r] = T(1);
  btran_updates();
  // b is nonzero only at r and at the updated positions: only their logical rows can be.
  T* const g = w_.fwork;
  for (std::uint32_t t = 0; t < steps_; ++t) g[t] = b[w_.step_pos[t]];
  std::uint32_t count = 0;
  for (std::uint32_t e = 0; e <= etas_; ++e) {
    const std::uint32_t k = e < etas_ ? w_.eta_pos[e] : r;
    if (w_.mark[k] != 0) continue;  // a position updated twice
    w_.mark[k] = 1;
    const Index info = w_.pos_info[k];
    if ((info & kKernelBit) != 0) continue;
    const T yi = -b[k];
    if (yi == T(0)) continue;
    y[info] = yi;
    rows[count++] = info;
    for (std::uint32_t q = p_.row_begin(info); q < p_.row_end(info); ++q) {
      const Index t = w_.col_step[p_.entry_col(q)];
      if (t != kNoIndex) g[t] -= p_.entry_value(q) * yi;
    }
  }
  btran_kernel(y, rows, &count);
  for (std::uint32_t e = 0; e <= etas_; ++e) {
    const std::uint32_t k = e < etas_ ? w_.eta_pos[e] : r;
    b[k] = T(0);
    w_.mark[k] = 0;
  }
  return count;
}

template <typename T>
bool BasisFactor<T>::update(std::uint32_t r, const T* alpha) noexcept {
  if (etas_ >= kMaxBasisUpdates) return false;
  const std::uint32_t start = used_;
  w_.eta_begin[etas_] = static_cast<FactorIndex>(used_);
  for (std::uint32_t k = 0; k < m_; ++k) {
    if (k != r && alpha[k] != T(0) && !push(static_cast<Index>(k), alpha[k])) {
      used_ = start;  // no room: the caller re-factorizes
      return false;
    }
  }
  w_.eta_pos[etas_] = static_cast<Index>(r);
  w_.eta_pivot[etas_] = alpha[r];
  ++etas_;
  w_.eta_begin[etas_] = static_cast<FactorIndex>(used_);
  return true;
}

template class BasisFactor<float>;
template class BasisFactor<double>;

}  // namespace eta::milp::detail
