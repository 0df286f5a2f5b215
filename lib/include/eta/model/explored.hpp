// Explored knowledge in bounded memory, two forms.
//
// A set of at most N rectangles, add_explored(set, r): a rectangle already covered by a stored one
// changes nothing; stored rectangles that r covers are removed; r is merged with a stored
// rectangle when their union is a rectangle (repeatedly, since a merge can enable another). When
// the set is full, the smallest stored rectangle is evicted if r is larger, otherwise r is dropped:
// the set never claims more area than was explored, and it keeps the largest pieces of what was.
// (The simulator's per-robot ground truth and CGO's group view use it.)
//
// A grid of N x N cells over the environment box, ExploredGrid<T, N> (a robot's memory in the
// planner): a cell is explored once its centre lies in a marked rectangle, so the memory never
// fills and never forgets. Rectangles are extracted from it for a MILP: the largest rectangles of
// explored cells inside a window (the ground a robot can reach this period), disjoint, largest
// first. An extracted rectangle claims at most half a cell (box / N per axis) beyond explored
// ground on each side. Each cell also keeps its age: periods since it was last sensed (a nibble,
// 0..kMaxCellAge; never sensed: kMaxCellAge), which grid_age() advances once per period and
// grid_mark() resets; the new-ground term (model/frontier.hpp) values ground by it.
#pragma once
#include "eta/model/world.hpp"

namespace eta::model {

enum class ExploreResult : std::uint8_t {
  Added,    ///< stored (possibly merged); for a grid: at least one cell newly explored
  Covered,  ///< already inside a stored rectangle; for a grid: every cell it marks was explored
  Evicted,  ///< stored after evicting the smallest rectangle
  Dropped,  ///< the set is full of larger rectangles
  Invalid   ///< lo >= hi or not finite
};

/// Adds r to set (capacity-erased). See the policy above.
template <typename T>
ExploreResult add_explored(VectorView<Rect<T>> set, const Rect<T>& r) noexcept;

extern template ExploreResult add_explored(VectorView<Rect<float>>, const Rect<float>&) noexcept;
extern template ExploreResult add_explored(VectorView<Rect<double>>, const Rect<double>&) noexcept;

/// The age a cell never sensed has, and where ages stop [periods].
inline constexpr std::uint8_t kMaxCellAge = 15;

/// A grid of cells, capacity-erased: `n` cells per side over `box`, one bit per cell (row-major,
/// bit (y * n + x)) and one age nibble per cell (cell k in the low nibble of byte k / 2 when k is
/// even); an invalid box (the default) means no grid yet, n 0 (or null pointers) no grid at all;
/// null ages: no ages (every cell reads kMaxCellAge).
template <typename T>
struct GridView {
  Rect<T>* box;
  std::uint8_t* bits;
  std::size_t n;
  std::uint8_t* ages = nullptr;
};

/// Forgets everything and lays the grid over `box` (a valid box; else the grid stays empty).
template <typename T>
void grid_reset(GridView<T> g, const Rect<T>& box) noexcept;
/// Marks every cell whose centre lies in r (closed) explored, age 0. Invalid for a bad rectangle
/// or no grid.
template <typename T>
ExploreResult grid_mark(GridView<T> g, const Rect<T>& r) noexcept;
/// Explored cells.
template <typename T>
std::size_t grid_explored_cells(GridView<T> g) noexcept;
/// Whether the cell holding p (a point of the box) is explored; false outside the box.
template <typename T>
bool grid_explored_at(GridView<T> g, const Point<T>& p) noexcept;
/// One period passes: every cell's age grows by one, up to kMaxCellAge.
template <typename T>
void grid_age(GridView<T> g) noexcept;
/// The age of cell (x, y) (kMaxCellAge outside the grid or without ages). Inline: the frontier
/// values read it per cell.
template <typename T>
inline std::uint8_t grid_age_at(GridView<T> g, std::size_t x, std::size_t y) noexcept {
  if (g.ages == nullptr || g.n == 0 || x >= g.n || y >= g.n) return kMaxCellAge;
  const std::size_t k = y * g.n + x;
  return static_cast<std::uint8_t>((k & 1) != 0 ? g.ages[k >> 1] >> 4 : g.ages[k >> 1] & 0x0Fu);
}
/// Up to `max` disjoint rectangles of explored cells inside `window` (cells whose centre lies
/// in it), each the largest (in cells; the first found on ties, scanning rows upward) among the
/// cells the earlier ones left. Written to out[0..); @return how many.
template <typename T>
std::size_t grid_extract(GridView<T> g, const Rect<T>& window, std::size_t max, Rect<T>* out) noexcept;

#define ETA_GRID_EXTERN(T)                                                                         \
  extern template void grid_reset(GridView<T>, const Rect<T>&) noexcept;                           \
  extern template ExploreResult grid_mark(GridView<T>, const Rect<T>&) noexcept;                   \
  extern template std::size_t grid_explored_cells(GridView<T>) noexcept;                           \
  extern template bool grid_explored_at(GridView<T>, const Point<T>&) noexcept;                    \
  extern template void grid_age(GridView<T>) noexcept;                                             \
  extern template std::size_t grid_extract(GridView<T>, const Rect<T>&, std::size_t, Rect<T>*) noexcept;
ETA_GRID_EXTERN(float)
ETA_GRID_EXTERN(double)
#undef ETA_GRID_EXTERN

/// Explored ground as N x N cells over the box (N * N / 8 bytes, and N * N / 2 of ages); N = 0: no grid (view().n == 0,
/// every call on it a no-op: Invalid, 0 cells, nothing extracted).
template <typename T, std::size_t N>
class ExploredGrid {
  static_assert(N <= 255, "cells are indexed by 8 bits per axis");

 public:
  GridView<T> view() noexcept { return GridView<T>{&box_, bits_, N, ages_}; }
  const Rect<T>& box() const noexcept { return box_; }
  /// Read-only cells, laid out as GridView's bits and ages.
  const std::uint8_t* bits() const noexcept { return bits_; }
  const std::uint8_t* ages() const noexcept { return ages_; }
  bool laid() const noexcept { return N > 0 && box_.lo.x < box_.hi.x && box_.lo.y < box_.hi.y; }
  std::size_t explored_cells() const noexcept { return grid_explored_cells(const_cast<ExploredGrid*>(this)->view()); }
  bool explored_at(const Point<T>& p) const noexcept { return grid_explored_at(const_cast<ExploredGrid*>(this)->view(), p); }
  /// The area of one cell [m^2].
  T cell_area() const noexcept { return N > 0 ? box_.area() / static_cast<T>(N * N) : T(0); }

 private:
  Rect<T> box_{};
  std::uint8_t bits_[N > 0 ? (N * N + 7) / 8 : 1] = {};
  std::uint8_t ages_[N > 0 ? (N * N + 1) / 2 : 1] = {};
};

}  // namespace eta::model
