// CGO, centralised global optimisation (spec section 4): the robots of one connected
// communication group, their united knowledge, one MILP. Separate groups solve separately.
#pragma once
#include <cstdint>

#include "eta/milp/solver.hpp"
#include "eta/model/heuristic.hpp"

namespace eta::model {

/// Labels the connected groups of the link graph at the robots' current positions (direct link:
/// distance <= min(c_i, c_j)); group[i] in [0, count), numbered in order of their lowest robot.
/// @return the number of groups. @pre group has w.robots.size() entries.
template <typename T>
std::size_t communication_groups(const WorldView<T>& w, std::uint8_t* group) noexcept;

/// The robots of group g with all of w's knowledge.
template <typename T, std::size_t N>
void group_world(const WorldView<T>& w, const std::uint8_t* group, std::uint8_t g, World<T, N>& out) noexcept {
  out = World<T, N>{};
  out.box = w.box;
  out.tau = w.tau;
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    if (group[i] == g) (void)out.robots.push_back(w.robots[i]);
  }
  for (const auto& t : w.targets) (void)out.targets.push_back(t);
  for (const auto& o : w.obstacles) (void)out.obstacles.push_back(o);
  for (const auto& e : w.explored) (void)out.explored.push_back(e);
}

template <typename T>
struct GroupResult {
  Status build = Status::Ok;          ///< formulation status (CapacityExceeded: the MILP did not fit)
  milp::MilpStatus status = milp::MilpStatus::InvalidInput;
  T objective = 0;                    ///< incumbent (weighted score the MILP claims)
  T bound = 0;                        ///< best bound
  T gap = 0;
  std::uint32_t nodes = 0;
  std::uint32_t pivots = 0;
  std::uint64_t time_us = 0;          ///< by Settings::clock, 0 without one
  std::uint32_t positions_replaced = 0;  ///< incumbent positions that failed the exact check
  FormulationStats stats;
  Weights weights;  ///< the objective's weights
};

/// Builds and solves the MILP of one group (usually group_world()'s result), then verifies
/// every position with the exact path length. positions (one per robot of w) receives the plan:
/// the incumbent where it passes, the robot's current position otherwise (also without one).
/// start (optional): the start incumbent (robots where they are) and the LP-completion heuristic.
/// max_hops: as for build_formulation (0: any path).
template <typename T>
GroupResult<T> solve_group(const WorldView<T>& w, milp::ProblemView<T>& p, const milp::WorkspaceView<T>& ws,
                           const milp::Settings<T>& settings, PathWorkspace<T>& paths, Point<T>* positions,
                           StartView<T>* start = nullptr, std::uint8_t max_hops = 0) noexcept;

extern template std::size_t communication_groups(const WorldView<float>&, std::uint8_t*) noexcept;
extern template std::size_t communication_groups(const WorldView<double>&, std::uint8_t*) noexcept;
extern template GroupResult<float> solve_group(const WorldView<float>&, milp::ProblemView<float>&,
                                               const milp::WorkspaceView<float>&, const milp::Settings<float>&,
                                               PathWorkspace<float>&, Point<float>*, StartView<float>*, std::uint8_t) noexcept;
extern template GroupResult<double> solve_group(const WorldView<double>&, milp::ProblemView<double>&,
                                                const milp::WorkspaceView<double>&, const milp::Settings<double>&,
                                                PathWorkspace<double>&, Point<double>*, StartView<double>*, std::uint8_t) noexcept;

}  // namespace eta::model
