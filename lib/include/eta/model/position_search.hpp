// A local search over the robots' end positions that scores them the way the task-allocation
// MILP does (formulation.hpp): the same polygons, margins, hop limit and weights, so a position
// set it finds becomes a MILP point of the same objective once start_solution() completes it.
// It is the planner's primal heuristic: the weak LP relaxation of the big-M relations (apart,
// outside, within) rarely leads the tree to an integer point, while the geometry does.
//
// Moves: one robot at a time, towards each compass direction in steps of its motion budget
// (b, b/2, ... b/16) and straight towards each target and each of its frontiers, clipped to the box and the L1 budget,
// never inside a known obstacle (with the MILP's clearance); pairs of robots: a robot into its
// frontier square with a neighbour pushed clear of it, chains over targets, steps apart. A move is kept when it raises the
// weighted score (Weights::sum), or keeps it and shrinks the weighted
// shortfall (how far the unmet relations are from holding), which leads across plateaus.
// Deterministic; no allocation; cost O(evaluations x (targets x robots + robots^2) x sides).
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"
#include "eta/model/formulation.hpp"
#include "eta/model/world.hpp"

namespace eta::model {

/// The MILP's view of a position set: the weighted score and how far unmet relations are off.
template <typename T>
struct PositionScore {
  std::int64_t weighted = 0;  ///< Weights::sum of T, C, A, E (offset included); kUnscored: not scored
  T shortfall = 0;            ///< weighted distance [m] the unmet relations miss by
};
/// PositionScore::weighted of a position set that was not scored (its world does not fit).
inline constexpr std::int64_t kUnscored = INT64_MIN;
/// A scoring allowance without a bound.
inline constexpr std::uint32_t kNoScoringLimit = 0xFFFFFFFFu;

/// The one order of position sets: a higher weighted score, else a shortfall smaller by more
/// than its rounding (relative 1e-6, absolute 1e-9 m).
template <typename T>
constexpr bool better(const PositionScore<T>& a, const PositionScore<T>& b) noexcept {
  if (a.weighted != b.weighted) return a.weighted > b.weighted;
  return a.shortfall < b.shortfall * (T(1) - T(1e-6)) - T(1e-9);
}

/// RelationView::frontiers_of: no further frontier of that robot.
inline constexpr std::uint8_t kNoFrontier = 0xFF;

/// What a descent remembers of a block of its moves (a robot's level-free single moves or its
/// compass steps, the chains, the pairs): its last run accepted nothing, started after `accepted`
/// accepted moves of the descent at compass level `level`, and scored `scored` position sets. Run
/// again with no move accepted since, it would try the same moves and reject them all again.
struct BlockMemo {
  std::uint32_t accepted = 0;
  std::uint32_t scored = 0;
  std::int8_t level = 0;
  bool valid = false;
};

/// Values one saved robot takes in RelationView::undo (its cover, link, apart, depth and frontier
/// values at the view's capacities).
constexpr std::size_t undo_stride(std::size_t robots, std::size_t targets, std::size_t explored) noexcept {
  return targets + 2 * robots + explored + kFrontiersPerRobot;
}

/// The relations' values of a position set, per robot (so that a move of one robot rescores in
/// O(targets + robots + explored) relation tests), and the search's scratch. Caller-owned;
/// capacities in the view.
template <typename T>
struct RelationView {
  T* cover = nullptr;  ///< [robots x max_targets] within_excess of robot i and target k
  T* link = nullptr;   ///< [robots x max_robots] within_excess of robots i and j at min(c_i, c_j)
  T* apart = nullptr;  ///< [robots x max_robots] apart_shortfall of i and j at s_i + s_j
  T* depth = nullptr;  ///< [robots x max_explored] outside_depth of robot i and rectangle r
  T* inside = nullptr; ///< [max_frontiers] inside_excess of frontier q's robot and its square
  /// [max_robots x kFrontiersPerRobot] robot i's frontiers as indices in w.frontiers, in the
  /// world's order, kNoFrontier (>= any frontier count) after the last (written by score_positions()).
  std::uint8_t* frontiers_of = nullptr;
  /// [2 max_robots + 2] the descent's blocks: per robot its level-free single moves and its
  /// compass steps, then the chains and the pairs.
  BlockMemo* blocks = nullptr;
  T* undo = nullptr;  ///< [2 undo_stride()] a move's two robots' values, kept to undo it
  std::size_t max_robots = 0, max_targets = 0, max_explored = 0, max_frontiers = 0;
};
template <typename T, std::size_t Robots>
struct RelationWorkspace {
  T cover[Robots * kMaxTargets];
  T link[Robots * Robots];
  T apart[Robots * Robots];
  T depth[Robots * kMaxExplored];
  T inside[Robots * kFrontiersPerRobot];
  std::uint8_t frontiers_of[Robots * kFrontiersPerRobot];
  BlockMemo blocks[2 * Robots + 2];
  T undo[2 * undo_stride(Robots, kMaxTargets, kMaxExplored)];
  constexpr RelationView<T> view() noexcept {
    RelationView<T> v{};
    v.cover = cover;
    v.link = link;
    v.apart = apart;
    v.depth = depth;
    v.inside = inside;
    v.frontiers_of = frontiers_of;
    v.blocks = blocks;
    v.undo = undo;
    v.max_frontiers = Robots * kFrontiersPerRobot;
    v.max_robots = Robots;
    v.max_targets = kMaxTargets;
    v.max_explored = kMaxExplored;
    return v;
  }
};

/// How improve_positions() spends its scorings.
enum class Descent : std::uint8_t {
  /// Every move of every robot in each pass (compass steps b, b/2, ... b/16 in turn), then the
  /// chains and pairs; within the default budget this is mostly one long pass.
  Sweep,
  /// Each robot keeps its compass step and halves it only when no direction at it helps; the
  /// chain and pair moves run only after a pass of single moves improved nothing. Descents end
  /// (no move helps) within far fewer scorings, which is what restarts need.
  Staged,
};

/// Scores positions `at` (one per robot of w) as formulation f counts them, filling rel.
/// weighted == kUnscored when w does not fit rel or a robot has more than kFrontiersPerRobot
/// frontiers (validate() refuses such a world; the searches below refuse it the same way).
template <typename T>
PositionScore<T> score_positions(const WorldView<T>& w, const Formulation& f, Span<const Point<T>> at,
                                 const RelationView<T>& rel) noexcept;

/// The search's test for rejecting a move before total() (fills rel as score_positions() does):
/// true only when positions `at` weigh less than `weighted` whatever their shortfall, from the
/// terms' counts in the order T, C, A, E, each with the most the terms after it can add. With
/// f's weights all >= 0 that is exactly when score_positions(...).weighted < weighted; with a
/// negative weight never. False when w does not fit rel.
template <typename T>
bool weighs_less(const WorldView<T>& w, const Formulation& f, Span<const Point<T>> at, const RelationView<T>& rel,
                 std::int64_t weighted) noexcept;

/// Improves `at` in place (robots whose columns p bounds to one point do not move) within at
/// most max(2, max_evaluations) scorings, and (stall > 0) within `stall` scorings after the
/// last move it kept (the start counts as kept); adds the scorings spent to *scorings when given.
/// @pre at holds a position per robot of w, each inside its columns' bounds. @return the score
/// of the final positions (weighted == kUnscored and `at` unchanged when w does not fit rel).
template <typename T>
PositionScore<T> improve_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p,
                                   Span<Point<T>> at, std::uint32_t max_evaluations, const RelationView<T>& rel,
                                   Descent descent = Descent::Sweep, std::uint32_t* scorings = nullptr,
                                   std::uint32_t stall = 0) noexcept;

/// Iterated local search from a descent's result: `restarts` times, one robot (drawn by a
/// deterministic generator seeded with `seed`) jumps to a point of its reach (columns' bounds,
/// L1 budget; a point inside a known obstacle leaves it where it is), a Staged descent of at
/// most max_evaluations scorings (and `stall` without a kept move, as improve_positions())
/// follows, and the better position set is kept. All restarts
/// together spend at most `budget` scorings (they stop when fewer than 2 are left); the
/// scorings spent are added to *scorings when given.
/// @pre at holds a position per robot of w, inside its columns' bounds, scored `score`.
/// @return the score of `at` on return (never worse than `score`).
template <typename T>
PositionScore<T> restart_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p,
                                   Span<Point<T>> at, PositionScore<T> score, std::uint32_t restarts,
                                   std::uint32_t max_evaluations, std::uint32_t seed, const RelationView<T>& rel,
                                   std::uint32_t budget = kNoScoringLimit, std::uint32_t* scorings = nullptr,
                                   std::uint32_t stall = 0) noexcept;

/// Moves p's LP positions into the robots' feasible sets (columns' bounds, L1 budget, outside
/// known obstacles; a robot that cannot be placed so stays where it is). @return at.
template <typename T>
void feasible_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, const T* lp_x,
                        Span<Point<T>> at) noexcept;
/// The same for positions `at` (in place).
template <typename T>
void clip_positions(const WorldView<T>& w, const Formulation& f, const milp::ProblemView<T>& p, Span<Point<T>> at) noexcept;

extern template PositionScore<float> score_positions(const WorldView<float>&, const Formulation&,
                                                     Span<const Point<float>>, const RelationView<float>&) noexcept;
extern template PositionScore<double> score_positions(const WorldView<double>&, const Formulation&,
                                                      Span<const Point<double>>, const RelationView<double>&) noexcept;
extern template bool weighs_less(const WorldView<float>&, const Formulation&, Span<const Point<float>>,
                                 const RelationView<float>&, std::int64_t) noexcept;
extern template bool weighs_less(const WorldView<double>&, const Formulation&, Span<const Point<double>>,
                                 const RelationView<double>&, std::int64_t) noexcept;
extern template PositionScore<float> improve_positions(const WorldView<float>&, const Formulation&,
                                                       const milp::ProblemView<float>&, Span<Point<float>>, std::uint32_t,
                                                       const RelationView<float>&, Descent, std::uint32_t*, std::uint32_t) noexcept;
extern template PositionScore<double> improve_positions(const WorldView<double>&, const Formulation&,
                                                        const milp::ProblemView<double>&, Span<Point<double>>,
                                                        std::uint32_t, const RelationView<double>&, Descent,
                                                        std::uint32_t*, std::uint32_t) noexcept;
extern template PositionScore<float> restart_positions(const WorldView<float>&, const Formulation&,
                                                       const milp::ProblemView<float>&, Span<Point<float>>,
                                                       PositionScore<float>, std::uint32_t, std::uint32_t, std::uint32_t,
                                                       const RelationView<float>&, std::uint32_t, std::uint32_t*, std::uint32_t) noexcept;
extern template PositionScore<double> restart_positions(const WorldView<double>&, const Formulation&,
                                                        const milp::ProblemView<double>&, Span<Point<double>>,
                                                        PositionScore<double>, std::uint32_t, std::uint32_t, std::uint32_t,
                                                        const RelationView<double>&, std::uint32_t, std::uint32_t*, std::uint32_t) noexcept;
extern template void clip_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                    Span<Point<float>>) noexcept;
extern template void clip_positions(const WorldView<double>&, const Formulation&, const milp::ProblemView<double>&,
                                    Span<Point<double>>) noexcept;
extern template void feasible_positions(const WorldView<float>&, const Formulation&, const milp::ProblemView<float>&,
                                        const float*, Span<Point<float>>) noexcept;
extern template void feasible_positions(const WorldView<double>&, const Formulation&, const milp::ProblemView<double>&,
                                        const double*, Span<Point<double>>) noexcept;

}  // namespace eta::model
