// The task-allocation MILP for a set of robots with given knowledge (spec sections 1-2):
// positions x_i, y_i; box and L1 motion budget; every known obstacle avoided (its outside, per
// obstacle); T on the inscribed polygon of the sensing disc; C through a sound hop-indexed
// reachability on direct links (w_ij = 1 only if i and j are connected in the link graph);
// A as an L-infinity disjunction; E by outside-indicators. Every relation goes through the
// presolving encodings of linearize.hpp, so binaries the reachable sets decide never appear.
// Objective: maximise alpha T + beta C + gamma A + delta E (lexicographic weights by default).
// Not yet: per-obstacle Manhattan detours (the caller checks positions with the exact path
// length, see verify_positions) and a travel tie-break.
#pragma once
#include <cstdint>

#include "eta/milp/model.hpp"
#include "eta/model/evaluator.hpp"
#include "eta/model/geometry.hpp"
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
  FormulationStats stats;
};

/// Builds the MILP of w into p (cleared first). weights: all zero -> lexicographic_weights().
/// @retval Status::Ok; InvalidArgument when validate() fails; CapacityExceeded when p is too
///         small (p's build status says so too) or there are more than kMaxRobots robots.
template <typename T>
Status build_formulation(const WorldView<T>& w, const Weights& weights, milp::ProblemView<T>& p,
                         Formulation& out) noexcept;

/// A feasible start for the solver (Settings::initial_solution) with the robots at `positions`
/// (usually where they are: always feasible): every binary 0 except what a hard constraint
/// needs, then greedily each objective column raised to 1 where one binary per violated row
/// repairs it. x has p.cols() entries. @return false when no feasible completion was found.
template <typename T>
bool start_solution(const milp::ProblemView<T>& p, const Formulation& f, Span<const Point<T>> positions, T* x) noexcept;

/// Replaces every position that fails the exact reachability check (rectilinear path among all
/// obstacles within speed x tau) by the robot's current position. @return positions replaced.
template <typename T>
std::uint32_t verify_positions(const WorldView<T>& w, Span<Point<T>> positions, PathWorkspace<T>& paths) noexcept;

extern template Status build_formulation(const WorldView<float>&, const Weights&, milp::ProblemView<float>&,
                                         Formulation&) noexcept;
extern template Status build_formulation(const WorldView<double>&, const Weights&, milp::ProblemView<double>&,
                                         Formulation&) noexcept;
extern template bool start_solution(const milp::ProblemView<float>&, const Formulation&, Span<const Point<float>>,
                                    float*) noexcept;
extern template bool start_solution(const milp::ProblemView<double>&, const Formulation&, Span<const Point<double>>,
                                    double*) noexcept;
extern template std::uint32_t verify_positions(const WorldView<float>&, Span<Point<float>>,
                                               PathWorkspace<float>&) noexcept;
extern template std::uint32_t verify_positions(const WorldView<double>&, Span<Point<double>>,
                                               PathWorkspace<double>&) noexcept;

}  // namespace eta::model
