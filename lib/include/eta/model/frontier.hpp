// The new-ground exploration term's frontiers, chosen outside the MILP (formulation.hpp gives
// each one indicator): per robot, the points of its reach whose sensing disc would newly sense
// the most, valuing ground by its age in an explored grid (explored.hpp), and looking past the
// reach along the way there, so that a robot in explored ground heads for unexplored ground
// farther away. Robots take their frontiers in id order and each claims the disc of its best one,
// so two robots are not sent to sense the same ground; ground already claimed (a robot that does
// not move this period, a peer's announced intention) is worth nothing.
// Deterministic; no allocation; cost O(robots x samples x lookahead x cells per disc), the cells
// per disc visited with a stride that keeps them at most kMaxDiscSpan^2.
#pragma once
#include <cstddef>

#include "eta/model/explored.hpp"
#include "eta/model/world.hpp"

namespace eta::model {

/// Ground that is already being sensed (or will be): a disc [m].
template <typename T>
struct Disc {
  Point<T> centre;
  T radius = 0;
};

/// How frontiers are chosen.
struct FrontierSettings {
  /// A frontier's square half-width as a percentage of its robot's sensing range.
  std::uint8_t half_percent = 30;
  /// Frontiers per robot (1..kFrontiersPerRobot): its best, then the best of the rest whose
  /// square does not overlap the first.
  std::uint8_t per_robot = kFrontiersPerRobot;
  /// Weight [percent] of the ground one reach further along the way, and of that three reaches
  /// further (the look past the reach).
  std::uint8_t ahead_percent = 50;
  std::uint8_t far_percent = 25;
};

/// Cells per side a disc is sampled with at most (the stride grows with the disc).
inline constexpr std::size_t kMaxDiscSpan = 12;

/// The new ground a disc senses, in age units (each cell's age, 0 where claimed), scaled to
/// cells of the full grid. 0 without a laid grid.
template <typename T>
T disc_gain(GridView<T> g, const Disc<T>& d, Span<const Disc<T>> claimed) noexcept;

/// Writes w's frontiers (w.robots' indices) into out[0..max) and returns how many. Robots with no
/// motion budget claim their disc and get none; the others, in id order, get up to
/// settings.per_robot frontiers of value >= 1 (kMaxFrontierValue: a disc of never-sensed ground
/// ahead and beyond), inside the box and outside w's obstacles, and claim their best one's disc.
/// `claimed`: ground other robots sense (not in w). The result passes validate().
template <typename T>
std::size_t choose_frontiers(GridView<T> g, const WorldView<T>& w, Span<const Disc<T>> claimed,
                             const FrontierSettings& settings, Frontier<T>* out, std::size_t max) noexcept;

extern template float disc_gain(GridView<float>, const Disc<float>&, Span<const Disc<float>>) noexcept;
extern template double disc_gain(GridView<double>, const Disc<double>&, Span<const Disc<double>>) noexcept;
extern template std::size_t choose_frontiers(GridView<float>, const WorldView<float>&, Span<const Disc<float>>,
                                             const FrontierSettings&, Frontier<float>*, std::size_t) noexcept;
extern template std::size_t choose_frontiers(GridView<double>, const WorldView<double>&, Span<const Disc<double>>,
                                             const FrontierSettings&, Frontier<double>*, std::size_t) noexcept;

}  // namespace eta::model
