// The exact evaluator: scores a configuration of robot positions in true Euclidean geometry.
// It is the single judge of quality: tables, metrics, the ETA update step and tests use it.
//   T: targets covered (target k needs `required` robots within sensing range)
//   C: unordered robot pairs connected in the link graph (direct link: distance <= min(c_i, c_j))
//   A: unordered pairs whose sensing discs do not overlap (distance >= s_i + s_j)
//   E: sum over robots of the explored rectangles the robot ends outside of (boundary = outside),
//      plus the value of each frontier (new ground, World::frontiers) its robot ends in
#pragma once
#include <cstdint>

#include "eta/model/world.hpp"

namespace eta::model {

/// Lexicographic weights: one unit of a higher term outweighs every lower term.
struct Weights {
  std::int64_t alpha = 0, beta = 0, gamma = 0, delta = 0;
  /// All zero (the default everywhere): "lexicographic, from the instance's bounds".
  constexpr bool automatic() const noexcept { return alpha == 0 && beta == 0 && gamma == 0 && delta == 0; }
  /// The weighted objective alpha T + beta C + gamma A + delta E (T targets covered, C pairs
  /// connected, A pairs apart, E robot-rectangle pairs outside plus frontier values), the one
  /// place it is written.
  constexpr std::int64_t sum(std::int64_t t, std::int64_t c, std::int64_t a, std::int64_t e) const noexcept {
    return alpha * t + beta * c + gamma * a + delta * e;
  }
};

/// Weights from the instance's bounds (n robots, e explored rectangles, F the most the frontiers
/// can add to E): delta = 1, gamma = n e + F + 1, beta = gamma (n(n-1)/2 + 1),
/// alpha = beta (n(n-1)/2 + 1).
Weights lexicographic_weights(std::size_t robots, std::size_t explored, std::size_t frontier_most = 0) noexcept;
/// w, or lexicographic_weights(robots, explored, frontier_most) when w.automatic().
Weights resolve_weights(const Weights& w, std::size_t robots, std::size_t explored, std::size_t frontier_most = 0) noexcept;
/// The most w's frontiers can add to E: per robot, its most valuable frontier (a robot's
/// frontiers are disjoint, formulation.hpp counts at most one of them).
template <typename T>
std::size_t frontier_most(const WorldView<T>& w) noexcept;

/// 32-bit words of a bit set over the targets of one world (ETA_MAX_TARGETS bits).
inline constexpr std::size_t kTargetWords = (kMaxTargets + 31) / 32;

struct Score {
  std::uint32_t covered = 0;    ///< T
  std::uint32_t connected = 0;  ///< C
  std::uint32_t apart = 0;      ///< A
  std::uint32_t explore = 0;    ///< E (rectangles outside plus new_ground)
  std::uint32_t new_ground = 0; ///< the frontiers' part of E
  std::int64_t weighted = 0;    ///< alpha T + beta C + gamma A + delta E
  /// Bit k % 32 of word k / 32: robot i senses target k (every target of the world).
  std::uint32_t covers[kMaxRobots][kTargetWords] = {};
  constexpr bool senses(std::size_t robot, std::size_t target) const noexcept {
    return ((covers[robot][target / 32] >> (target % 32)) & 1u) != 0;
  }
};

/// Labels the connected components of the link graph of robots at `positions` (direct link:
/// distance <= min(c_i, c_j)): component[i] in [0, count), numbered in order of their lowest
/// robot. @return count. @pre positions.size() <= robots.size() <= kMaxRobots entries used.
template <typename T>
std::size_t link_components(Span<const Robot<T>> robots, Span<const Point<T>> positions,
                            std::uint8_t* component) noexcept;

/// Scores robots at `positions` (one per robot of w, in order) with weights wt.
/// @pre positions has w.robots.size() entries (a WorldView holds at most kMaxTargets targets).
template <typename T>
Score evaluate(const WorldView<T>& w, Span<const Point<T>> positions, const Weights& wt) noexcept;

extern template std::size_t frontier_most(const WorldView<float>&) noexcept;
extern template std::size_t frontier_most(const WorldView<double>&) noexcept;
extern template std::size_t link_components(Span<const Robot<float>>, Span<const Point<float>>,
                                            std::uint8_t*) noexcept;
extern template std::size_t link_components(Span<const Robot<double>>, Span<const Point<double>>,
                                            std::uint8_t*) noexcept;
extern template Score evaluate(const WorldView<float>&, Span<const Point<float>>, const Weights&) noexcept;
extern template Score evaluate(const WorldView<double>&, Span<const Point<double>>, const Weights&) noexcept;

}  // namespace eta::model
