// A fixed-capacity MILP:  min/max  c'x + offset  s.t.  row_lo <= A x <= row_hi,  col_lb <= x <= col_ub,
// x_j integer for integer/binary columns. Bounds may be +-infinity. A is stored by rows (CSR), in
// the order the builder adds them. Problem<T, R, C, NZ> owns the storage; ProblemView<T> is the
// capacity-erased builder/reader that algorithms take.
//
// The builder latches its first error: after a failed call every later call is a no-op and
// build_status() (also checked by solve()) tells what went wrong.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>

#include "eta/containers/span.hpp"
#include "eta/detail/numeric.hpp"
#include "eta/status.hpp"

namespace eta::milp {

using Index = std::uint16_t;                       ///< row / column index
inline constexpr Index kNoIndex = 0xFFFF;           ///< returned by a failed add_col / add_row

template <typename T>
constexpr T infinity() noexcept {
  return std::numeric_limits<T>::infinity();
}

enum class ColType : std::uint8_t { Continuous, Integer, Binary };
enum class Sense : std::uint8_t { Minimize, Maximize };

/// One nonzero of a row: A[row][col] = value.
template <typename T>
struct Entry {
  Index col;
  T value;
};

/// How much of a problem's storage something needs (rows, columns, nonzeros): for sizing a
/// Problem / Workspace at compile time. Sums and multiples of sizes are sizes.
struct ProblemSize {
  std::size_t rows = 0, cols = 0, nnz = 0;
  constexpr ProblemSize operator+(const ProblemSize& o) const noexcept { return {rows + o.rows, cols + o.cols, nnz + o.nnz}; }
  constexpr ProblemSize operator*(std::size_t k) const noexcept { return {rows * k, cols * k, nnz * k}; }
  constexpr bool fits_in(const ProblemSize& o) const noexcept { return rows <= o.rows && cols <= o.cols && nnz <= o.nnz; }
};

/// Sizes and scalar data of a problem (the part of it that is not an array).
template <typename T>
struct ProblemHeader {
  Index rows = 0;
  Index cols = 0;
  std::uint32_t nnz = 0;
  Sense sense = Sense::Minimize;
  T objective_offset = 0;
  Status build_status = Status::Ok;
};

/// Where a problem's arrays are and how large they are, set field by field (by name: two arrays
/// of the same type cannot be swapped by position). Problem<T, R, C, NZ>::view() fills one.
template <typename T>
struct ProblemStorage {
  ProblemHeader<T>* header = nullptr;
  T* col_lb = nullptr;               ///< [max_cols]
  T* col_ub = nullptr;               ///< [max_cols]
  T* cost = nullptr;                 ///< [max_cols]
  ColType* col_type = nullptr;       ///< [max_cols]
  T* row_lo = nullptr;               ///< [max_rows]
  T* row_hi = nullptr;               ///< [max_rows]
  std::uint32_t* row_start = nullptr;  ///< [max_rows + 1]
  Index* entry_col = nullptr;        ///< [max_nnz]
  T* entry_val = nullptr;            ///< [max_nnz]
  Index max_rows = 0, max_cols = 0;
  std::uint32_t max_nnz = 0;
};

template <typename T>
class ProblemView {
 public:
  constexpr explicit ProblemView(const ProblemStorage<T>& s) noexcept
      : h_(s.header), col_lb_(s.col_lb), col_ub_(s.col_ub), cost_(s.cost), col_type_(s.col_type),
        row_lo_(s.row_lo), row_hi_(s.row_hi), row_start_(s.row_start), entry_col_(s.entry_col),
        entry_val_(s.entry_val), max_rows_(s.max_rows), max_cols_(s.max_cols), max_nnz_(s.max_nnz) {}

  /// Empties the problem (capacity unchanged, build status reset).
  void clear() noexcept {
    *h_ = ProblemHeader<T>{};
    row_start_[0] = 0;
  }

  /// Adds a column with bounds [lb, ub] (either may be infinite) and objective coefficient cost.
  /// Binary columns get their bounds intersected with [0, 1].
  /// @return its index, or kNoIndex (CapacityExceeded: no room; InvalidArgument: NaN, lb > ub,
  ///         lb = +inf or ub = -inf, infinite cost).
  Index add_col(T lb, T ub, T cost, ColType type = ColType::Continuous) noexcept {
    if (h_->build_status != Status::Ok) return kNoIndex;
    if (h_->cols >= max_cols_) return fail(Status::CapacityExceeded);
    if (type == ColType::Binary) {
      lb = lb > 0 ? lb : T(0);
      ub = ub < 1 ? ub : T(1);
    }
    if (is_nan(lb) || is_nan(ub) || !(lb <= ub) || lb == infinity<T>() || ub == -infinity<T>() ||
        !is_finite(cost)) {
      return fail(Status::InvalidArgument);
    }
    const Index j = h_->cols++;
    col_lb_[j] = lb;
    col_ub_[j] = ub;
    cost_[j] = cost;
    col_type_[j] = type;
    return j;
  }

  /// Adds the row lo <= sum(entries) <= hi (lo = -inf / hi = +inf for one-sided rows, lo = hi for
  /// equalities). Entries must name existing columns, each at most once; zero values are skipped.
  /// @return its index, or kNoIndex (CapacityExceeded, or InvalidArgument for NaN/inf
  ///         coefficients, lo > hi, a bad or repeated column).
  Index add_row(Span<const Entry<T>> entries, T lo, T hi) noexcept {
    if (h_->build_status != Status::Ok) return kNoIndex;
    if (h_->rows >= max_rows_) return fail(Status::CapacityExceeded);
    if (is_nan(lo) || is_nan(hi) || !(lo <= hi) || lo == infinity<T>() || hi == -infinity<T>()) {
      return fail(Status::InvalidArgument);
    }
    const std::uint32_t start = h_->nnz;
    std::uint32_t k = start;
    for (const Entry<T>& e : entries) {
      if (e.col >= h_->cols || !is_finite(e.value)) return fail(Status::InvalidArgument);
      if (e.value == T(0)) continue;
      for (std::uint32_t q = start; q < k; ++q) {
        if (entry_col_[q] == e.col) return fail(Status::InvalidArgument);
      }
      if (k >= max_nnz_) return fail(Status::CapacityExceeded);
      entry_col_[k] = e.col;
      entry_val_[k] = e.value;
      ++k;
    }
    const Index i = h_->rows++;
    row_lo_[i] = lo;
    row_hi_[i] = hi;
    h_->nnz = k;
    row_start_[i + 1] = k;
    return i;
  }

  /// Removes the rows from `rows` on (e.g. the cuts a solve appended); rows >= rows() is a no-op.
  void truncate_rows(Index rows) noexcept {
    if (rows >= h_->rows) return;
    h_->rows = rows;
    h_->nnz = row_start_[rows];
  }

  void set_sense(Sense s) noexcept { h_->sense = s; }
  void set_objective_offset(T offset) noexcept { h_->objective_offset = offset; }
  /// Changes column j's objective coefficient / bounds. @retval OutOfRange, InvalidArgument.
  Status set_cost(Index j, T cost) noexcept {
    if (j >= h_->cols) return Status::OutOfRange;
    if (!is_finite(cost)) return Status::InvalidArgument;
    cost_[j] = cost;
    return Status::Ok;
  }
  Status set_col_bounds(Index j, T lb, T ub) noexcept {
    if (j >= h_->cols) return Status::OutOfRange;
    if (is_nan(lb) || is_nan(ub) || !(lb <= ub)) return Status::InvalidArgument;
    col_lb_[j] = lb;
    col_ub_[j] = ub;
    return Status::Ok;
  }

  Status build_status() const noexcept { return h_->build_status; }
  Index rows() const noexcept { return h_->rows; }
  Index cols() const noexcept { return h_->cols; }
  std::uint32_t nnz() const noexcept { return h_->nnz; }
  Index max_rows() const noexcept { return max_rows_; }
  Index max_cols() const noexcept { return max_cols_; }
  std::uint32_t max_nnz() const noexcept { return max_nnz_; }
  Sense sense() const noexcept { return h_->sense; }
  T objective_offset() const noexcept { return h_->objective_offset; }
  T col_lb(Index j) const noexcept { return col_lb_[j]; }
  T col_ub(Index j) const noexcept { return col_ub_[j]; }
  T cost(Index j) const noexcept { return cost_[j]; }
  ColType col_type(Index j) const noexcept { return col_type_[j]; }
  bool is_integer(Index j) const noexcept { return col_type_[j] != ColType::Continuous; }
  T row_lo(Index i) const noexcept { return row_lo_[i]; }
  T row_hi(Index i) const noexcept { return row_hi_[i]; }
  /// Row i's nonzeros are entries row_begin(i) .. row_end(i)-1.
  std::uint32_t row_begin(Index i) const noexcept { return row_start_[i]; }
  std::uint32_t row_end(Index i) const noexcept { return row_start_[i + 1]; }
  Index entry_col(std::uint32_t k) const noexcept { return entry_col_[k]; }
  T entry_value(std::uint32_t k) const noexcept { return entry_val_[k]; }

  /// Objective value of x (ncols values) in the problem's own sense, offset included.
  T objective_of(const T* x) const noexcept {
    T z = h_->objective_offset;
    for (Index j = 0; j < h_->cols; ++j) z += cost_[j] * x[j];
    return z;
  }

  static bool is_nan(T v) noexcept { return v != v; }  // NOLINT: self-comparison is the NaN test
  static bool is_finite(T v) noexcept { return eta::detail::finite(v); }

 private:
  Index fail(Status s) noexcept {
    h_->build_status = s;
    return kNoIndex;
  }

  ProblemHeader<T>* h_;
  T* col_lb_;
  T* col_ub_;
  T* cost_;
  ColType* col_type_;
  T* row_lo_;
  T* row_hi_;
  std::uint32_t* row_start_;
  Index* entry_col_;
  T* entry_val_;
  Index max_rows_;
  Index max_cols_;
  std::uint32_t max_nnz_;
};

/// Storage for a problem of at most R rows, C columns and NZ nonzeros.
template <typename T, std::size_t R, std::size_t C, std::size_t NZ>
class Problem {
  static_assert(R >= 1 && R < kNoIndex && C >= 1 && C < kNoIndex, "16-bit indices");
  static_assert(NZ >= 1 && NZ <= 0xFFFFFFFFu, "32-bit nonzero count");

 public:
  constexpr Problem() noexcept = default;
  constexpr ProblemView<T> view() noexcept {
    return view(static_cast<Index>(R), static_cast<Index>(C), static_cast<std::uint32_t>(NZ));
  }
  /// A view that uses at most the given part of this storage (each clamped to the capacity):
  /// for running a builder against a smaller budget, e.g. to test what happens when it runs out.
  constexpr ProblemView<T> view(Index max_rows, Index max_cols, std::uint32_t max_nnz) noexcept {
    ProblemStorage<T> s;
    s.header = &header_;
    s.col_lb = col_lb_;
    s.col_ub = col_ub_;
    s.cost = cost_;
    s.col_type = col_type_;
    s.row_lo = row_lo_;
    s.row_hi = row_hi_;
    s.row_start = row_start_;
    s.entry_col = entry_col_;
    s.entry_val = entry_val_;
    s.max_rows = max_rows < R ? max_rows : static_cast<Index>(R);
    s.max_cols = max_cols < C ? max_cols : static_cast<Index>(C);
    s.max_nnz = max_nnz < NZ ? max_nnz : static_cast<std::uint32_t>(NZ);
    return ProblemView<T>(s);
  }

 private:
  ProblemHeader<T> header_{};
  T col_lb_[C]{};
  T col_ub_[C]{};
  T cost_[C]{};
  ColType col_type_[C]{};
  T row_lo_[R]{};
  T row_hi_[R]{};
  std::uint32_t row_start_[R + 1]{};
  Index entry_col_[NZ]{};
  T entry_val_[NZ]{};
};

}  // namespace eta::milp
