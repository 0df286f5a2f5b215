// Exact rectilinear (L1) shortest paths among axis-aligned rectangular obstacles inside the
// environment box. The path may run along an obstacle's side, but not through a zero-width gap:
// between two obstacles that touch, or between an obstacle and the box wall it touches.
// Dijkstra on the Hanan grid (the x and y coordinates of both end points and of every obstacle
// side and the box), which contains a shortest rectilinear path; fixed memory, no recursion.
#pragma once
#include <cstdint>

#include "eta/model/world.hpp"

namespace eta::model {

inline constexpr std::size_t kGridLines = 2 * kMaxObstacles + 4;  ///< coordinates per axis

/// Scratch memory for one shortest-path query (caller-owned; 6.8 KiB in float by default).
template <typename T>
struct PathWorkspace {
  T xs[kGridLines];
  T ys[kGridLines];
  T dist[kGridLines * kGridLines];
  std::uint8_t done[kGridLines * kGridLines];
};

/// Length of a shortest rectilinear path from a to b among `obstacles` inside `box` [m];
/// +infinity when b cannot be reached (or a / b is outside the box or inside an obstacle).
template <typename T>
T rectilinear_distance(const Point<T>& a, const Point<T>& b, const Rect<T>& box, Span<const Rect<T>> obstacles,
                       PathWorkspace<T>& ws) noexcept;

/// True when b is reachable from a by a rectilinear path of length <= budget (+ tol).
template <typename T>
bool reachable(const Point<T>& a, const Point<T>& b, T budget, const Rect<T>& box, Span<const Rect<T>> obstacles,
               PathWorkspace<T>& ws) noexcept;

extern template float rectilinear_distance(const Point<float>&, const Point<float>&, const Rect<float>&,
                                           Span<const Rect<float>>, PathWorkspace<float>&) noexcept;
extern template double rectilinear_distance(const Point<double>&, const Point<double>&, const Rect<double>&,
                                            Span<const Rect<double>>, PathWorkspace<double>&) noexcept;
extern template bool reachable(const Point<float>&, const Point<float>&, float, const Rect<float>&,
                               Span<const Rect<float>>, PathWorkspace<float>&) noexcept;
extern template bool reachable(const Point<double>&, const Point<double>&, double, const Rect<double>&,
                               Span<const Rect<double>>, PathWorkspace<double>&) noexcept;

}  // namespace eta::model
