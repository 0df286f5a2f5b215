// Sparse LU factorization of a simplex basis with product-form updates, in the fixed storage of
// a WorkspaceView (private to lib/src/milp).
//
// The basis B (m x m) holds, at each position k, column head[k] of [A | -I]. A basic logical
// n+i is the column -e_i: it covers row i. The rows no basic logical covers (the kernel rows)
// and the structural basic columns (the kernel columns) form the kernel K; B is, up to
// permutations, [[K, 0], [A_LS, -I]], so only K is factorized:
//   P K Q = L U   (left-looking; columns in ascending order of their kernel nonzeros, pivot row
//                  by threshold partial pivoting with the Markowitz choice: among entries within
//                  kPivotThreshold of the column's largest, the row with the fewest nonzeros)
// L (unit lower) and U are stored by columns (LU steps) in one pool; the updates after the
// factorization are product-form eta columns appended to the same pool. Memory: O(nnz(L+U)
// + nnz(etas)) entries, never more than the pool; an update that does not fit asks for a
// re-factorization, a factorization that does not fit reports Full.
//
// Solves, all O(nnz) (no m x m storage anywhere):
//   ftran  B a = b   (b by row, a by basis position)
//   btran  B'y = c   (c by basis position, y by row)
#pragma once
#include <cstdint>

#include "eta/milp/solver.hpp"

namespace eta::milp::detail {

enum class FactorStatus : std::uint8_t { Ok, Singular, Full };

template <typename T>
class BasisFactor {
 public:
  BasisFactor(const ProblemView<T>& p, const WorkspaceView<T>& w) noexcept;

  /// Copies A by columns into the workspace. @pre p.nnz() <= w.max_nnz (solve() checks).
  void load_columns() noexcept;
  /// The problem gained rows (appended cuts): the row count and the column copy of A follow.
  void rows_added() noexcept {
    m_ = p_.rows();
    load_columns();
  }

  /// Factorizes the basis head[0..m). `tol`: smallest pivot accepted (absolute, after
  /// scaling by the column's largest entry). On Singular or Full no solve may be used.
  FactorStatus factor(const Index* head, T tol) noexcept;

  /// a = B^-1 rhs. rhs by row (m values, unchanged), out by basis position.
  void ftran(const T* rhs, T* out) noexcept;
  /// a = B^-1 (column q of [A | -I]), by basis position.
  void ftran_column(std::uint32_t q, T* out) noexcept;
  /// y' = c' B^-1. c by basis position (m values, unchanged), y by row.
  void btran(const T* c, T* y) noexcept;
  /// y' = e_r' B^-1: row r of the inverse, by row (all m values written); rows[0..result) are
  /// the rows where y is nonzero (at most m, no repeats). Costs O(updates + LU + the rows of A
  /// the result touches), not O(m) beyond clearing y.
  std::uint32_t btran_unit(std::uint32_t r, T* y, Index* rows) noexcept;

  /// Records that position r's column was replaced by the column whose ftran is alpha (by
  /// position). @return false when there is no room left: the caller must re-factorize.
  bool update(std::uint32_t r, const T* alpha) noexcept;

  std::uint32_t updates() const noexcept { return etas_; }
  /// Entries of the pool in use (LU + updates), and the peak since construction.
  std::uint32_t used() const noexcept { return used_; }
  std::uint32_t peak() const noexcept { return peak_; }

  /// Fraction of a column's largest candidate below which no pivot is taken (threshold pivoting).
  static constexpr T kPivotThreshold = T(0.1);

 private:
  bool push(Index idx, T val) noexcept;
  // The factorization's steps (factor()).
  /// Logicals to their rows, the structural columns of head into the kernel (steps_ of them).
  /// @return false when a logical is basic twice.
  bool split_basis(const Index* head) noexcept;
  /// Kernel columns by ascending count of kernel nonzeros (stable), with the rows' counts.
  void order_kernel() noexcept;
  /// Kernel column t scattered into fwork and reduced by the L columns before it; its rows in
  /// pattern, *cmax its largest original entry. @return the rows touched.
  std::uint32_t load_reduced_column(std::uint32_t t, T* cmax) noexcept;
  /// Threshold pivoting with Markowitz's choice among the rows not pivoted yet. kNoIndex: none.
  Index choose_pivot_row(std::uint32_t np, T cmax, T tol) const noexcept;
  /// Step t's U and L entries into the pool, pivot row pr. @return Full when the pool is.
  FactorStatus store_step(std::uint32_t t, Index pr, std::uint32_t np) noexcept;
  /// Kernel solve and logical rows: from fwork (by row, consumed; kernel rows) into out (by
  /// position; holds -b_i at each logical row's position on entry).
  void ftran_work(T* out) noexcept;
  void apply_etas(T* out) const noexcept;
  /// c' E_k^-1 ... E_1^-1 on bwork (each update changes only its own position's entry).
  void btran_updates() noexcept;
  /// U'g = g then L'y_K = g over the kernel (g in fwork by step); nonzero rows go to rows
  /// (when not null) at *count.
  void btran_kernel(T* y, Index* rows, std::uint32_t* count) noexcept;
  T col_value(std::uint32_t e) const noexcept { return p_.entry_value(w_.col_entry[e]); }

  const ProblemView<T>& p_;
  WorkspaceView<T> w_;
  std::uint32_t m_ = 0;
  std::uint32_t n_ = 0;
  std::uint32_t steps_ = 0;   ///< kernel dimension
  std::uint32_t used_ = 0;    ///< pool entries in use
  std::uint32_t peak_ = 0;
  std::uint32_t etas_ = 0;
};

extern template class BasisFactor<float>;
extern template class BasisFactor<double>;

}  // namespace eta::milp::detail
