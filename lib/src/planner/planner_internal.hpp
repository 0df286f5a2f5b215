// Internal to lib/src/planner: the helpers the planner's files share (not installed).
#pragma once
#include "eta/detail/numeric.hpp"
#include "eta/planner/planner.hpp"

namespace eta::planner::internal {
using T = Scalar;  ///< the planner's geometry type, in its files

constexpr T kHalfStep = T(0.5) / static_cast<T>(wire::kPositionScale);  ///< fixed-point half resolution [m]
constexpr T kTrimDepth = 8 * kHalfStep;  ///< an obstacle copy may be trimmed this far back to a robot [m]

inline bool has_intentions(Mode m) noexcept { return m != Mode::Directives; }
inline bool has_directives(Mode m) noexcept { return m != Mode::Intentions; }

inline T dist2(const Point<T>& a, const Point<T>& b) noexcept {
  const T dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}
/// Squared distance from p to rectangle r (0 inside).
inline T dist2(const Point<T>& p, const Rect<T>& r) noexcept {
  const T dx = p.x < r.lo.x ? r.lo.x - p.x : (p.x > r.hi.x ? p.x - r.hi.x : T(0));
  const T dy = p.y < r.lo.y ? r.lo.y - p.y : (p.y > r.hi.y ? p.y - r.hi.y : T(0));
  return dx * dx + dy * dy;
}
/// Of `items`, the one with the largest distance(item) if that exceeds `than`, else nullptr: the
/// entry a full keep-the-nearest store gives up for a new one at `than`.
template <typename Item, typename Distance>
Item* farthest_beyond(Item* begin, Item* end, T than, Distance distance) noexcept {
  Item* far = nullptr;
  for (Item* it = begin; it != end; ++it) {
    const T d = distance(*it);
    if (d > than) {
      than = d;
      far = it;
    }
  }
  return far;
}
inline bool finite_point(const Point<T>& p) noexcept { return detail::finite(p.x) && detail::finite(p.y); }
inline bool valid_rect(const Rect<T>& r) noexcept {
  return finite_point(r.lo) && finite_point(r.hi) && r.lo.x < r.hi.x && r.lo.y < r.hi.y;
}
inline bool near(const Rect<T>& a, const Rect<T>& b) noexcept {
  const T tol = 4 * kHalfStep;
  return detail::abs_of(a.lo.x - b.lo.x) <= tol && detail::abs_of(a.lo.y - b.lo.y) <= tol &&
         detail::abs_of(a.hi.x - b.hi.x) <= tol && detail::abs_of(a.hi.y - b.hi.y) <= tol;
}
inline wire::Pt to_wire(const Point<T>& p) noexcept { return wire::Pt{static_cast<float>(p.x), static_cast<float>(p.y)}; }
inline Point<T> from_wire(const wire::Pt& p) noexcept { return Point<T>{static_cast<T>(p.x), static_cast<T>(p.y)}; }
inline std::uint8_t sat8(std::uint32_t v) noexcept { return v > 255 ? 255 : static_cast<std::uint8_t>(v); }

/// Weights for comparing scores of different local problems (their sizes differ).
inline model::Weights compare_weights(const model::Weights& user, Exploration e) noexcept {
  return model::resolve_weights(user, kMaxLocalRobots, kMaxExplored,
                                e == Exploration::NewGround ? kMaxLocalRobots * model::kMaxFrontierValue : 0);
}
/// A phase's result from its solve's outcome: Ok with an answer (or with the plan kept after a
/// limit); InvalidArgument when the local world was refused (info().world says why);
/// CapacityExceeded when even the smallest local problem did not fit.
inline Status phase_status(milp::MilpStatus st) noexcept {
  if (st == milp::MilpStatus::InvalidInput) return Status::InvalidArgument;
  if (st == milp::MilpStatus::CapacityExceeded) return Status::CapacityExceeded;
  return Status::Ok;
}

}  // namespace eta::planner::internal
