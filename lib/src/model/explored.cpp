#include "eta/model/explored.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::model {
namespace {
using eta::detail::finite;
/// The union of a and b when it is a rectangle (they share a full side, or one covers the other).
template <typename T>
bool union_is_rect(const Rect<T>& a, const Rect<T>& b, Rect<T>* out) noexcept {
  const bool same_x = a.lo.x == b.lo.x && a.hi.x == b.hi.x;
  const bool same_y = a.lo.y == b.lo.y && a.hi.y == b.hi.y;
  if (same_x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y) {
    *out = Rect<T>{{a.lo.x, a.lo.y < b.lo.y ? a.lo.y : b.lo.y}, {a.hi.x, a.hi.y > b.hi.y ? a.hi.y : b.hi.y}};
    return true;
  }
  if (same_y && a.lo.x <= b.hi.x && b.lo.x <= a.hi.x) {
    *out = Rect<T>{{a.lo.x < b.lo.x ? a.lo.x : b.lo.x, a.lo.y}, {a.hi.x > b.hi.x ? a.hi.x : b.hi.x, a.hi.y}};
    return true;
  }
  return false;
}
/// Finite corners and a positive extent on both axes.
template <typename T>
bool proper(const Rect<T>& r) noexcept {
  return finite(r.lo.x) && finite(r.lo.y) && finite(r.hi.x) && finite(r.hi.y) && r.lo.x < r.hi.x && r.lo.y < r.hi.y;
}
}  // namespace

template <typename T>
ExploreResult add_explored(VectorView<Rect<T>> set, const Rect<T>& r) noexcept {
  if (!proper(r)) return ExploreResult::Invalid;
  for (const Rect<T>& s : set) {
    if (s.contains(r)) return ExploreResult::Covered;
  }
  Rect<T> cur = r;
  // Remove what cur covers and merge while a union is a rectangle; every merge grows cur.
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < set.size();) {
      Rect<T> merged;
      if (cur.contains(set[i])) {
        (void)set.erase(i);
        changed = true;
      } else if (union_is_rect(cur, set[i], &merged)) {
        cur = merged;
        (void)set.erase(i);
        changed = true;
      } else {
        ++i;
      }
    }
  }
  if (!set.full()) {
    (void)set.push_back(cur);
    return ExploreResult::Added;
  }
  std::size_t smallest = 0;
  for (std::size_t i = 1; i < set.size(); ++i) {
    if (set[i].area() < set[smallest].area()) smallest = i;
  }
  if (!(cur.area() > set[smallest].area())) return ExploreResult::Dropped;
  set[smallest] = cur;
  return ExploreResult::Evicted;
}

template ExploreResult add_explored(VectorView<Rect<float>>, const Rect<float>&) noexcept;
template ExploreResult add_explored(VectorView<Rect<double>>, const Rect<double>&) noexcept;

namespace {
template <typename T>
bool laid(const GridView<T>& g) noexcept {
  return g.n > 0 && g.box != nullptr && g.bits != nullptr && g.box->lo.x < g.box->hi.x && g.box->lo.y < g.box->hi.y;
}
/// Cells [first, last) of an axis of n cells from lo, each cw wide, whose centre lies in [a, b].
template <typename T>
void centre_range(T a, T b, T lo, T cw, std::size_t n, std::size_t* first, std::size_t* last) noexcept {
  const T top = static_cast<T>(n) + 1;
  // centre i at lo + (i + 1/2) cw: in [a, b] for ceil((a - lo)/cw - 1/2) <= i <= floor((b - lo)/cw - 1/2)
  const T f = detail::min_of(detail::max_of((a - lo) / cw - T(0.5), T(-1)), top);
  const T l = detail::min_of(detail::max_of((b - lo) / cw - T(0.5), T(-1)), top);
  const T cf = -detail::floor_of(-f), fl = detail::floor_of(l) + 1;
  *first = cf <= 0 ? 0 : static_cast<std::size_t>(cf);
  *last = fl <= 0 ? 0 : static_cast<std::size_t>(fl);
  if (*first > n) *first = n;
  if (*last > n) *last = n;
}
template <typename T>
T cell_edge(T lo, T hi, std::size_t i, std::size_t n) noexcept {
  return i >= n ? hi : lo + (hi - lo) * static_cast<T>(i) / static_cast<T>(n);
}
template <typename T>
bool bit(const GridView<T>& g, std::size_t x, std::size_t y) noexcept {
  const std::size_t k = y * g.n + x;
  return ((static_cast<unsigned>(g.bits[k >> 3]) >> (k & 7u)) & 1u) != 0;
}
struct CellRect {
  std::uint8_t x0, y0, x1, y1;  ///< cells [x0, x1) x [y0, y1)
};
}  // namespace

template <typename T>
void grid_reset(GridView<T> g, const Rect<T>& box) noexcept {
  if (g.n == 0 || g.box == nullptr || g.bits == nullptr) return;  // no grid
  for (std::size_t k = 0; k < (g.n * g.n + 7) / 8; ++k) g.bits[k] = 0;
  if (g.ages != nullptr) {
    for (std::size_t k = 0; k < (g.n * g.n + 1) / 2; ++k) g.ages[k] = static_cast<std::uint8_t>(kMaxCellAge * 17u);
  }
  *g.box = proper(box) ? box : Rect<T>{};
}

template <typename T>
ExploreResult grid_mark(GridView<T> g, const Rect<T>& r) noexcept {
  if (!laid(g) || !proper(r)) return ExploreResult::Invalid;
  const Rect<T>& b = *g.box;
  const T cw = (b.hi.x - b.lo.x) / static_cast<T>(g.n), ch = (b.hi.y - b.lo.y) / static_cast<T>(g.n);
  std::size_t x0, x1, y0, y1;
  centre_range(r.lo.x, r.hi.x, b.lo.x, cw, g.n, &x0, &x1);
  centre_range(r.lo.y, r.hi.y, b.lo.y, ch, g.n, &y0, &y1);
  bool added = false;
  for (std::size_t y = y0; y < y1; ++y) {
    for (std::size_t x = x0; x < x1; ++x) {
      const std::size_t k = y * g.n + x;
      const std::uint8_t m = static_cast<std::uint8_t>(1u << (k & 7));
      added = added || (g.bits[k >> 3] & m) == 0;
      g.bits[k >> 3] = static_cast<std::uint8_t>(g.bits[k >> 3] | m);
      if (g.ages != nullptr) g.ages[k >> 1] = static_cast<std::uint8_t>(g.ages[k >> 1] & ((k & 1) != 0 ? 0x0Fu : 0xF0u));
    }
  }
  return added ? ExploreResult::Added : ExploreResult::Covered;
}

template <typename T>
std::size_t grid_explored_cells(GridView<T> g) noexcept {
  std::size_t count = 0;
  for (std::size_t k = 0; k < g.n * g.n; ++k) count += (static_cast<unsigned>(g.bits[k >> 3]) >> (k & 7u)) & 1u;
  return count;
}

template <typename T>
bool grid_explored_at(GridView<T> g, const Point<T>& p) noexcept {
  if (!laid(g) || !g.box->contains(p)) return false;
  const Rect<T>& b = *g.box;
  const T fx = (p.x - b.lo.x) / (b.hi.x - b.lo.x) * static_cast<T>(g.n), fy = (p.y - b.lo.y) / (b.hi.y - b.lo.y) * static_cast<T>(g.n);
  const std::size_t x = fx >= static_cast<T>(g.n) ? g.n - 1 : static_cast<std::size_t>(fx);
  const std::size_t y = fy >= static_cast<T>(g.n) ? g.n - 1 : static_cast<std::size_t>(fy);
  return bit(g, x, y);
}

template <typename T>
void grid_age(GridView<T> g) noexcept {
  if (!laid(g) || g.ages == nullptr) return;
  for (std::size_t k = 0; k < (g.n * g.n + 1) / 2; ++k) {
    const unsigned lo = g.ages[k] & 0x0Fu, hi = g.ages[k] >> 4;
    g.ages[k] = static_cast<std::uint8_t>((lo < kMaxCellAge ? lo + 1 : lo) | ((hi < kMaxCellAge ? hi + 1 : hi) << 4));
  }
}

template <typename T>
std::size_t grid_extract(GridView<T> g, const Rect<T>& window, std::size_t max, Rect<T>* out) noexcept {
  if (!laid(g) || !finite(window.lo.x) || !finite(window.lo.y) || !finite(window.hi.x) || !finite(window.hi.y)) return 0;
  const Rect<T>& b = *g.box;
  const T cw = (b.hi.x - b.lo.x) / static_cast<T>(g.n), ch = (b.hi.y - b.lo.y) / static_cast<T>(g.n);
  std::size_t x0, x1, y0, y1;
  centre_range(window.lo.x, window.hi.x, b.lo.x, cw, g.n, &x0, &x1);
  centre_range(window.lo.y, window.hi.y, b.lo.y, ch, g.n, &y0, &y1);
  if (max > kMaxExplored) max = kMaxExplored;
  CellRect taken[kMaxExplored];
  std::size_t count = 0;
  std::uint8_t height[256];  // explored, untaken cells ending at the current row (n <= 255)
  std::uint8_t stack[256];
  if (g.n > 255) return 0;
  while (count < max) {
    std::size_t best_area = 0;
    CellRect best{};
    for (std::size_t x = x0; x < x1; ++x) height[x] = 0;
    for (std::size_t y = y0; y < y1; ++y) {
      for (std::size_t x = x0; x < x1; ++x) {
        bool free = bit(g, x, y);
        for (std::size_t q = 0; q < count && free; ++q) {
          free = !(x >= taken[q].x0 && x < taken[q].x1 && y >= taken[q].y0 && y < taken[q].y1);
        }
        height[x] = free ? static_cast<std::uint8_t>(height[x] + 1) : std::uint8_t{0};
      }
      // The largest rectangle under the histogram of this row (a stack of rising heights).
      std::size_t top = 0;
      for (std::size_t x = x0; x <= x1; ++x) {
        const std::size_t h = x < x1 ? height[x] : 0;
        while (top > 0 && height[stack[top - 1]] >= h) {
          const std::size_t hx = height[stack[--top]];
          const std::size_t left = top > 0 ? std::size_t{stack[top - 1]} + 1 : x0;
          const std::size_t area = hx * (x - left);
          if (area > best_area) {
            best_area = area;
            best = CellRect{static_cast<std::uint8_t>(left), static_cast<std::uint8_t>(y + 1 - hx), static_cast<std::uint8_t>(x),
                            static_cast<std::uint8_t>(y + 1)};
          }
        }
        if (x < x1) stack[top++] = static_cast<std::uint8_t>(x);
      }
    }
    if (best_area == 0) break;
    taken[count] = best;
    out[count] = Rect<T>{{cell_edge(b.lo.x, b.hi.x, best.x0, g.n), cell_edge(b.lo.y, b.hi.y, best.y0, g.n)},
                         {cell_edge(b.lo.x, b.hi.x, best.x1, g.n), cell_edge(b.lo.y, b.hi.y, best.y1, g.n)}};
    ++count;
  }
  return count;
}

#define ETA_GRID_INSTANTIATE(T)                                                         \
  template void grid_reset(GridView<T>, const Rect<T>&) noexcept;                       \
  template ExploreResult grid_mark(GridView<T>, const Rect<T>&) noexcept;               \
  template std::size_t grid_explored_cells(GridView<T>) noexcept;                       \
  template bool grid_explored_at(GridView<T>, const Point<T>&) noexcept;                \
  template void grid_age(GridView<T>) noexcept;                                         \
  template std::size_t grid_extract(GridView<T>, const Rect<T>&, std::size_t, Rect<T>*) noexcept;
ETA_GRID_INSTANTIATE(float)
ETA_GRID_INSTANTIATE(double)
#undef ETA_GRID_INSTANTIATE

}  // namespace eta::model
