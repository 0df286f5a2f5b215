#include "eta/model/world.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::model {
namespace {
using eta::detail::finite;
template <typename T>
bool finite(const Point<T>& p) noexcept {
  return finite(p.x) && finite(p.y);
}
template <typename T>
bool finite(const Rect<T>& r) noexcept {
  return finite(r.lo) && finite(r.hi);
}
template <typename T>
bool proper(const Rect<T>& r) noexcept {
  return r.lo.x < r.hi.x && r.lo.y < r.hi.y;
}
}  // namespace

const char* to_string(WorldStatus s) noexcept {
  switch (s) {
    case WorldStatus::Ok: return "ok";
    case WorldStatus::NotFinite: return "not_finite";
    case WorldStatus::BadBox: return "bad_box";
    case WorldStatus::BadPeriod: return "bad_period";
    case WorldStatus::NegativeRange: return "negative_range";
    case WorldStatus::BadObstacle: return "bad_obstacle";
    case WorldStatus::BadExplored: return "bad_explored";
    case WorldStatus::BadRequirement: return "bad_requirement";
    case WorldStatus::OutsideBox: return "outside_box";
    case WorldStatus::InsideObstacle: return "inside_obstacle";
    case WorldStatus::DuplicateId: return "duplicate_id";
    case WorldStatus::TooMany: return "too_many";
    case WorldStatus::BadFrontier: return "bad_frontier";
    case WorldStatus::kCount: break;
  }
  return "unknown";
}

template <typename T>
WorldStatus validate(const WorldView<T>& w) noexcept {
  // 1. Every number finite.
  bool ok = finite(w.box) && finite(w.tau);
  for (const Robot<T>& r : w.robots) ok = ok && finite(r.pos) && finite(r.speed) && finite(r.sensing) && finite(r.comm);
  for (const Target<T>& t : w.targets) ok = ok && finite(t.pos);
  for (const Rect<T>& o : w.obstacles) ok = ok && finite(o);
  for (const Rect<T>& e : w.explored) ok = ok && finite(e);
  for (const Frontier<T>& f : w.frontiers) ok = ok && finite(f.pos) && finite(f.half);
  if (!ok) return WorldStatus::NotFinite;
  // 2. Shapes and ranges.
  if (!proper(w.box)) return WorldStatus::BadBox;
  if (!(w.tau > T(0))) return WorldStatus::BadPeriod;
  for (const Robot<T>& r : w.robots) {
    if (r.speed < T(0) || !(r.sensing > T(0)) || !(r.comm > T(0))) return WorldStatus::NegativeRange;
  }
  for (const Rect<T>& o : w.obstacles) {
    if (!proper(o)) return WorldStatus::BadObstacle;
  }
  for (const Rect<T>& e : w.explored) {
    if (!proper(e)) return WorldStatus::BadExplored;
  }
  for (const Target<T>& t : w.targets) {
    if (t.required == 0) return WorldStatus::BadRequirement;
  }
  // 3. Positions.
  for (const Robot<T>& r : w.robots) {
    if (!w.box.contains(r.pos)) return WorldStatus::OutsideBox;
  }
  for (const Target<T>& t : w.targets) {
    if (!w.box.contains(t.pos)) return WorldStatus::OutsideBox;
  }
  for (const Robot<T>& r : w.robots) {
    for (const Rect<T>& o : w.obstacles) {
      if (o.interior_contains(r.pos)) return WorldStatus::InsideObstacle;
    }
  }
  // 4. Identities.
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    if (w.robots[i].id == 0xFFFF) return WorldStatus::DuplicateId;  // the broadcast id
    for (std::size_t j = 0; j < i; ++j) {
      if (w.robots[i].id == w.robots[j].id) return WorldStatus::DuplicateId;
    }
  }
  for (std::size_t i = 0; i < w.targets.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (w.targets[i].id == w.targets[j].id) return WorldStatus::DuplicateId;
    }
  }
  // 5. Frontiers (checked last: a status added after the others keeps their order).
  for (const Frontier<T>& f : w.frontiers) {
    if (f.robot >= w.robots.size() || !(f.half > T(0)) || !w.box.contains(f.pos) || f.value == 0 ||
        f.value > kMaxFrontierValue) {
      return WorldStatus::BadFrontier;
    }
  }
  for (std::size_t a = 0; a < w.frontiers.size(); ++a) {  // one robot's squares: disjoint, kFrontiersPerRobot at most
    std::size_t same = 0;
    for (std::size_t b = 0; b < a; ++b) {
      same += w.frontiers[a].robot == w.frontiers[b].robot ? 1u : 0u;
      if (same >= kFrontiersPerRobot) return WorldStatus::BadFrontier;
      const Frontier<T>& f = w.frontiers[a];
      const Frontier<T>& g = w.frontiers[b];
      const T dx = f.pos.x > g.pos.x ? f.pos.x - g.pos.x : g.pos.x - f.pos.x;
      const T dy = f.pos.y > g.pos.y ? f.pos.y - g.pos.y : g.pos.y - f.pos.y;
      if (f.robot == g.robot && dx <= f.half + g.half && dy <= f.half + g.half) return WorldStatus::BadFrontier;
    }
  }
  return WorldStatus::Ok;
}

template WorldStatus validate(const WorldView<float>&) noexcept;
template WorldStatus validate(const WorldView<double>&) noexcept;

}  // namespace eta::model
