// The state one planning call sees: robots, known targets, rectangular obstacles, explored
// rectangles, the environment box and the period. Plain data with fixed capacities; validate()
// tells what is wrong with a state before anything plans on it.
// Units: positions and ranges in metres [m], speeds in [m/s], the period tau in [s].
#pragma once
#include <cstdint>

#include "eta/config.hpp"
#include "eta/containers/fixed_vector.hpp"

namespace eta::model {

template <typename T>
struct Point {
  T x = 0;
  T y = 0;
};

/// Axis-aligned rectangle [lo.x, hi.x] x [lo.y, hi.y]; valid when lo < hi in both axes.
template <typename T>
struct Rect {
  Point<T> lo;
  Point<T> hi;
  T area() const noexcept { return (hi.x - lo.x) * (hi.y - lo.y); }
  /// p in the closed rectangle.
  bool contains(const Point<T>& p) const noexcept {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
  }
  /// p strictly inside (an obstacle's boundary is free space).
  bool interior_contains(const Point<T>& p) const noexcept {
    return p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y;
  }
  bool contains(const Rect& r) const noexcept {
    return r.lo.x >= lo.x && r.hi.x <= hi.x && r.lo.y >= lo.y && r.hi.y <= hi.y;
  }
};

template <typename T>
struct Robot {
  std::uint16_t id = 0;  ///< unique in the team, 0..65534 (0xFFFF is the broadcast id)
  Point<T> pos;         ///< [m]
  T speed = 0;          ///< v [m/s], >= 0
  T sensing = 0;        ///< s [m], > 0
  T comm = 0;           ///< c [m], > 0
};

template <typename T>
struct Target {
  std::uint8_t id = 0;        ///< unique among targets
  Point<T> pos;               ///< predicted position at the end of the period [m]
  std::uint8_t required = 1;  ///< rho: robots needed to cover it, >= 1
};

/// New ground one robot can sense this period (the new-ground E term, model/frontier.hpp): E
/// gains `value` when robot `robot` (its index in the world) ends in the square of half-width
/// `half` [m] around `pos`. A robot's frontiers are disjoint squares, so it earns at most one.
template <typename T>
struct Frontier {
  Point<T> pos;              ///< [m]
  T half = 0;                ///< half-width of the square [m], > 0
  std::uint8_t robot = 0;    ///< index into the world's robots
  std::uint8_t value = 0;    ///< 1..kMaxFrontierValue
  Rect<T> square() const noexcept { return Rect<T>{{pos.x - half, pos.y - half}, {pos.x + half, pos.y + half}}; }
};
/// The most a frontier is worth (E per robot, the new-ground term).
inline constexpr std::uint8_t kMaxFrontierValue = 15;
/// Frontiers a world holds per robot.
inline constexpr std::size_t kFrontiersPerRobot = 2;

/// Distinct reasons a world state is rejected.
enum class [[nodiscard]] WorldStatus : std::uint8_t {
  Ok = 0,
  NotFinite,        ///< a NaN or infinite number
  BadBox,           ///< the environment box is empty or inverted
  BadPeriod,        ///< tau <= 0
  NegativeRange,    ///< speed < 0, or sensing / communication range <= 0
  BadObstacle,      ///< an obstacle with lo >= hi in some axis
  BadExplored,      ///< an explored rectangle with lo >= hi in some axis
  BadRequirement,   ///< a target requiring 0 robots
  OutsideBox,       ///< a robot or target outside the environment box
  InsideObstacle,   ///< a robot strictly inside a known obstacle
  DuplicateId,      ///< two robots or two targets with one id
  TooMany,          ///< more items than the compile-time capacity (reported by the builders)
  BadFrontier,      ///< a frontier of no robot, half-width <= 0 or outside the box, value 0 or over kMaxFrontierValue,
                    ///< overlapping another of its robot's, or a robot's (kFrontiersPerRobot + 1)-th
  kCount
};

const char* to_string(WorldStatus s) noexcept;

template <typename T, std::size_t Robots = kMaxRobots>
struct World {
  Rect<T> box;  ///< the environment
  T tau = 0;    ///< planning period [s]
  FixedVector<Robot<T>, Robots> robots;
  FixedVector<Target<T>, kMaxTargets> targets;
  FixedVector<Rect<T>, kMaxObstacles> obstacles;
  FixedVector<Rect<T>, kMaxExplored> explored;
  std::uint8_t explorers = 0;  ///< E counts robots [0, explorers) only (0: every robot)
  FixedVector<Frontier<T>, kFrontiersPerRobot * Robots> frontiers;  ///< E's new-ground frontiers (explorers do not limit them)
};

/// A capacity-erased, read-only view of a world, which the algorithms take.
template <typename T>
struct WorldView {
  Rect<T> box;
  T tau;
  Span<const Robot<T>> robots;
  Span<const Target<T>> targets;
  Span<const Rect<T>> obstacles;
  Span<const Rect<T>> explored;
  std::uint8_t explorers = 0;  ///< as World::explorers
  Span<const Frontier<T>> frontiers{};
  /// The robots whose E counts: [0, explorer_count()).
  std::size_t explorer_count() const noexcept {
    return explorers == 0 || explorers > robots.size() ? robots.size() : std::size_t{explorers};
  }
};

template <typename T, std::size_t Robots>
WorldView<T> view(const World<T, Robots>& w) noexcept {
  return WorldView<T>{w.box, w.tau, w.robots.span(), w.targets.span(), w.obstacles.span(), w.explored.span(), w.explorers,
                      w.frontiers.span()};
}

/// Checks a state; the first problem found decides the status (order as in WorldStatus).
template <typename T>
WorldStatus validate(const WorldView<T>& w) noexcept;

extern template WorldStatus validate(const WorldView<float>&) noexcept;
extern template WorldStatus validate(const WorldView<double>&) noexcept;

}  // namespace eta::model
