#include "eta/model/cgo.hpp"

namespace eta::model {

template <typename T>
std::size_t communication_groups(const WorldView<T>& w, std::uint8_t* group) noexcept {
  const std::size_t n = w.robots.size() < kMaxRobots ? w.robots.size() : kMaxRobots;
  Point<T> at[kMaxRobots];
  for (std::size_t i = 0; i < n; ++i) at[i] = w.robots[i].pos;
  return link_components(w.robots, Span<const Point<T>>(at, n), group);
}

template <typename T>
GroupResult<T> solve_group(const WorldView<T>& w, milp::ProblemView<T>& p, const milp::WorkspaceView<T>& ws,
                           const milp::Settings<T>& settings_in, PathWorkspace<T>& paths, Point<T>* positions,
                           StartView<T>* start, std::uint8_t max_hops) noexcept {
  milp::Settings<T> settings = settings_in;
  GroupResult<T> out;
  const std::size_t n = w.robots.size();
  for (std::size_t i = 0; i < n; ++i) positions[i] = w.robots[i].pos;
  const std::uint64_t t0 = settings.clock != nullptr ? settings.clock(settings.clock_ctx) : 0;
  Formulation f;
  out.build = build_formulation(w, Weights{}, p, f, max_hops);
  out.stats = f.stats;
  out.weights = f.weights;
  if (out.build != Status::Ok) {
    out.status = out.build == Status::CapacityExceeded ? milp::MilpStatus::CapacityExceeded
                                                       : milp::MilpStatus::InvalidInput;
    return out;
  }
  if (start != nullptr && index_columns(p, f, w, *start)) {
    if (start_solution(*start, Span<const Point<T>>(positions, n), start->x)) settings.initial_solution = start->x;
    settings.heuristic = &complete_lp_positions<T>;
    settings.heuristic_ctx = start;
  }
  const milp::Result<T> r = milp::solve(p, ws, settings);
  out.status = r.status;
  out.objective = r.objective;
  out.bound = r.best_bound;
  out.gap = r.gap;
  out.nodes = r.nodes;
  out.pivots = r.iterations;
  if (r.has_incumbent()) {
    for (std::size_t i = 0; i < n; ++i) positions[i] = Point<T>{r.x[f.x[i]], r.x[f.y[i]]};
    out.positions_replaced = verify_positions(w, Span<Point<T>>(positions, n), paths);
  }
  if (settings.clock != nullptr) out.time_us = settings.clock(settings.clock_ctx) - t0;
  return out;
}

template std::size_t communication_groups(const WorldView<float>&, std::uint8_t*) noexcept;
template std::size_t communication_groups(const WorldView<double>&, std::uint8_t*) noexcept;
template GroupResult<float> solve_group(const WorldView<float>&, milp::ProblemView<float>&,
                                        const milp::WorkspaceView<float>&, const milp::Settings<float>&,
                                        PathWorkspace<float>&, Point<float>*, StartView<float>*, std::uint8_t) noexcept;
template GroupResult<double> solve_group(const WorldView<double>&, milp::ProblemView<double>&,
                                         const milp::WorkspaceView<double>&, const milp::Settings<double>&,
                                         PathWorkspace<double>&, Point<double>*, StartView<double>*, std::uint8_t) noexcept;

}  // namespace eta::model
