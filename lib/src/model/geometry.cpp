#include "eta/model/geometry.hpp"

#include <limits>

#include "eta/detail/numeric.hpp"

namespace eta::model {
namespace {
using eta::detail::abs_of;
using eta::detail::finite;


/// Sorted unique values; returns the count. @pre n <= kGridLines.
template <typename T>
std::size_t sort_unique(T* v, std::size_t n) noexcept {
  for (std::size_t i = 1; i < n; ++i) {  // insertion sort: n is small
    const T key = v[i];
    std::size_t j = i;
    while (j > 0 && v[j - 1] > key) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = key;
  }
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (m == 0 || v[i] > v[m - 1]) v[m++] = v[i];
  }
  return m;
}

template <typename T>
T clamp(T v, T lo, T hi) noexcept {
  return v < lo ? lo : (v > hi ? hi : v);
}

/// Is the axis segment from (x0, y) to (x1, y) (horizontal) or (x, y0)-(x, y1) (vertical) free?
/// `c` is the fixed coordinate, [s0, s1] the span along the other axis (an elementary grid step).
template <typename T>
bool segment_free(bool horizontal, T c, T s0, T s1, const Rect<T>& box, Span<const Rect<T>> obstacles) noexcept {
  const T mid = (s0 + s1) / T(2);
  bool side_lo = horizontal ? c == box.lo.y : c == box.lo.x;  // wall just below / left
  bool side_hi = horizontal ? c == box.hi.y : c == box.hi.x;  // wall just above / right
  for (const Rect<T>& o : obstacles) {
    const T olo_c = horizontal ? o.lo.y : o.lo.x;
    const T ohi_c = horizontal ? o.hi.y : o.hi.x;
    const T olo_s = horizontal ? o.lo.x : o.lo.y;
    const T ohi_s = horizontal ? o.hi.x : o.hi.y;
    if (!(olo_s < mid && mid < ohi_s)) continue;
    if (olo_c < c && c < ohi_c) return false;  // through the interior
    if (ohi_c == c) side_lo = true;            // the obstacle lies against it from below / left
    if (olo_c == c) side_hi = true;
  }
  return !(side_lo && side_hi);  // a zero-width corridor is no corridor
}

}  // namespace

template <typename T>
T rectilinear_distance(const Point<T>& a, const Point<T>& b, const Rect<T>& box, Span<const Rect<T>> obstacles,
                       PathWorkspace<T>& ws) noexcept {
  const T inf = std::numeric_limits<T>::infinity();
  if (!finite(a.x) || !finite(a.y) || !finite(b.x) || !finite(b.y)) return inf;
  if (!box.contains(a) || !box.contains(b)) return inf;
  for (const Rect<T>& o : obstacles) {
    if (o.interior_contains(a) || o.interior_contains(b)) return inf;
  }
  const T l1 = abs_of(a.x - b.x) + abs_of(a.y - b.y);
  // A box spanned by a and b whose interior no obstacle touches holds a monotone path.
  if (a.x != b.x && a.y != b.y) {
    const T bx0 = a.x < b.x ? a.x : b.x, bx1 = a.x < b.x ? b.x : a.x;
    const T by0 = a.y < b.y ? a.y : b.y, by1 = a.y < b.y ? b.y : a.y;
    bool clear = true;
    for (const Rect<T>& o : obstacles) {
      if (o.lo.x < bx1 && o.hi.x > bx0 && o.lo.y < by1 && o.hi.y > by0) {
        clear = false;
        break;
      }
    }
    if (clear) return l1;
  }
  if (obstacles.size() > kMaxObstacles) return inf;
  // Hanan grid.
  std::size_t nx = 0, ny = 0;
  ws.xs[nx++] = a.x;
  ws.xs[nx++] = b.x;
  ws.xs[nx++] = box.lo.x;
  ws.xs[nx++] = box.hi.x;
  ws.ys[ny++] = a.y;
  ws.ys[ny++] = b.y;
  ws.ys[ny++] = box.lo.y;
  ws.ys[ny++] = box.hi.y;
  for (const Rect<T>& o : obstacles) {
    ws.xs[nx++] = clamp(o.lo.x, box.lo.x, box.hi.x);
    ws.xs[nx++] = clamp(o.hi.x, box.lo.x, box.hi.x);
    ws.ys[ny++] = clamp(o.lo.y, box.lo.y, box.hi.y);
    ws.ys[ny++] = clamp(o.hi.y, box.lo.y, box.hi.y);
  }
  nx = sort_unique(ws.xs, nx);
  ny = sort_unique(ws.ys, ny);
  std::size_t src = 0, dst = 0;
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t v = i * ny + j;
      ws.dist[v] = inf;
      ws.done[v] = 0;
      if (ws.xs[i] == a.x && ws.ys[j] == a.y) src = v;
      if (ws.xs[i] == b.x && ws.ys[j] == b.y) dst = v;
    }
  }
  // Dijkstra, O(V^2) with no heap (V <= kGridLines^2).
  ws.dist[src] = T(0);
  const std::size_t nv = nx * ny;
  for (;;) {
    std::size_t u = nv;
    for (std::size_t v = 0; v < nv; ++v) {
      if (ws.done[v] == 0 && ws.dist[v] < inf && (u == nv || ws.dist[v] < ws.dist[u])) u = v;
    }
    if (u == nv) return inf;
    if (u == dst) return ws.dist[u];
    ws.done[u] = 1;
    const std::size_t i = u / ny, j = u % ny;
    const auto relax = [&](std::size_t v, T w) {
      if (ws.done[v] == 0 && ws.dist[u] + w < ws.dist[v]) ws.dist[v] = ws.dist[u] + w;
    };
    if (i + 1 < nx && segment_free(true, ws.ys[j], ws.xs[i], ws.xs[i + 1], box, obstacles)) {
      relax(u + ny, ws.xs[i + 1] - ws.xs[i]);
    }
    if (i > 0 && segment_free(true, ws.ys[j], ws.xs[i - 1], ws.xs[i], box, obstacles)) {
      relax(u - ny, ws.xs[i] - ws.xs[i - 1]);
    }
    if (j + 1 < ny && segment_free(false, ws.xs[i], ws.ys[j], ws.ys[j + 1], box, obstacles)) {
      relax(u + 1, ws.ys[j + 1] - ws.ys[j]);
    }
    if (j > 0 && segment_free(false, ws.xs[i], ws.ys[j - 1], ws.ys[j], box, obstacles)) {
      relax(u - 1, ws.ys[j] - ws.ys[j - 1]);
    }
  }
}

template <typename T>
bool reachable(const Point<T>& a, const Point<T>& b, T budget, const Rect<T>& box, Span<const Rect<T>> obstacles,
               PathWorkspace<T>& ws) noexcept {
  const T d = rectilinear_distance(a, b, box, obstacles, ws);
  const T tol = (sizeof(T) >= 8 ? T(1e-9) : T(1e-5)) * (T(1) + budget);
  return d <= budget + tol;
}

template float rectilinear_distance(const Point<float>&, const Point<float>&, const Rect<float>&,
                                    Span<const Rect<float>>, PathWorkspace<float>&) noexcept;
template double rectilinear_distance(const Point<double>&, const Point<double>&, const Rect<double>&,
                                     Span<const Rect<double>>, PathWorkspace<double>&) noexcept;
template bool reachable(const Point<float>&, const Point<float>&, float, const Rect<float>&, Span<const Rect<float>>,
                        PathWorkspace<float>&) noexcept;
template bool reachable(const Point<double>&, const Point<double>&, double, const Rect<double>&,
                        Span<const Rect<double>>, PathWorkspace<double>&) noexcept;

}  // namespace eta::model
