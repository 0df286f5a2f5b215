// The task-allocation MILP for a set of robots with given knowledge (spec sections 1-2):
// positions x_i, y_i; box and L1 motion budget; every known obstacle avoided (its outside, per
// obstacle); T on the inscribed polygon of the sensing disc; C through a sound hop-indexed
// reachability on direct links (w_ij = 1 only if i and j are connected in the link graph);
// A as an L-infinity disjunction; E by outside-indicators. Every relation goes through the
// presolving encodings of linearize.hpp, so binaries the reachable sets decide never appear.
// Objective: maximise alpha T + beta C + gamma A + delta E (lexicographic weights by default).
// Motion is checked per obstacle only by its end point (outside); the exact rectilinear path
// among all obstacles is checked afterwards (verify_positions, the planner's candidates), and a
// position that fails it is never returned.
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"
#include "eta/model/evaluator.hpp"
#include "eta/model/geometry.hpp"
#include "eta/model/linearize.hpp"
#include "eta/model/world.hpp"

namespace eta::model {

struct FormulationStats {
  std::uint16_t binaries = 0;        ///< binary columns in the MILP
  std::uint16_t binaries_naive = 0;  ///< binaries a formulation without presolve would have
  std::uint16_t rows = 0;
  std::uint16_t cols = 0;
};

struct Formulation {
  milp::Index x[kMaxRobots];  ///< column of robot i's x
  milp::Index y[kMaxRobots];
  Weights weights;
  std::uint8_t hops = 0;  ///< C counts pairs connected through at most this many links
  FormulationStats stats;
};

/// Builds the MILP of w into p (cleared first). weights: all zero -> lexicographic_weights().
/// max_hops: C counts pairs connected through at most this many links (0: any number, i.e.
/// n - 1). Fewer hops stay sound (never claim a pair that is not connected) and cost fewer rows:
/// each hop level adds up to 3 rows per pair and intermediate robot.
/// @retval Status::Ok; InvalidArgument when validate() fails; CapacityExceeded when p is too
///         small (p's build status says so too) or there are more than kMaxRobots robots.
template <typename T>
Status build_formulation(const WorldView<T>& w, const Weights& weights, milp::ProblemView<T>& p,
                         Formulation& out, std::uint8_t max_hops = 0) noexcept;

/// The largest MILP build_formulation() makes of a world with these counts (the size when the
/// bounds leave every relation open; max_hops as build_formulation() reads it): a Problem and
/// Workspace of this size never run out on such a world. Sections as build_formulation() adds
/// them: positions (2 columns, 4 diamond rows), obstacles, T (per target: within per robot, the
/// covered binary and its row), A, E, C's links, then per hop level beyond the first, per pair,
/// a column and two rows per intermediate robot and the pair's reach column and row; per
/// frontier (new ground) an inside indicator, per robot with two or more a sum row.
constexpr milp::ProblemSize formulation_size(std::size_t robots, std::size_t targets, std::size_t obstacles,
                                             std::size_t explored, std::size_t max_hops = 0,
                                             std::size_t frontiers = 0) noexcept {
  const std::size_t n = robots, pairs = n * (n - (n > 0 ? 1 : 0)) / 2;
  const std::size_t hops = max_hops == 0 || max_hops >= n ? (n > 0 ? n - 1 : 0) : max_hops;
  const std::size_t levels = hops >= 2 ? hops - 1 : 0;
  const std::size_t via = n >= 2 ? n - 2 : 0;
  const milp::ProblemSize positions{4, 2, 8};
  const milp::ProblemSize target = within_size(false) * n + milp::ProblemSize{1, 1, n + 1};
  const milp::ProblemSize level = (milp::ProblemSize{2, 1, 4} * via + milp::ProblemSize{1, 1, n}) * pairs;
  return positions * n + outside_size(true) * (n * obstacles) + target * targets + kApartSize * pairs +
         outside_size(false) * (n * explored) + within_size(true) * pairs + level * levels + kInsideSize * frontiers +
         milp::ProblemSize{1, 0, 0} * (frontiers / 2 < n ? frontiers / 2 : n) + milp::ProblemSize{0, 0, frontiers};
}

/// Replaces every position that fails the exact reachability check (rectilinear path among all
/// obstacles within speed x tau) by the robot's current position. @return positions replaced.
template <typename T>
std::uint32_t verify_positions(const WorldView<T>& w, Span<Point<T>> positions, PathWorkspace<T>& paths) noexcept;

extern template Status build_formulation(const WorldView<float>&, const Weights&, milp::ProblemView<float>&,
                                         Formulation&, std::uint8_t) noexcept;
extern template Status build_formulation(const WorldView<double>&, const Weights&, milp::ProblemView<double>&,
                                         Formulation&, std::uint8_t) noexcept;
extern template std::uint32_t verify_positions(const WorldView<float>&, Span<Point<float>>,
                                               PathWorkspace<float>&) noexcept;
extern template std::uint32_t verify_positions(const WorldView<double>&, Span<Point<double>>,
                                               PathWorkspace<double>&) noexcept;

}  // namespace eta::model
