// The production image (nosys, NDEBUG, no heap): links the library the way firmware does,
// with caller-owned static workspaces, so that its size, its stack use and the absence of
// any allocator can be checked at build time. Never run for results; see benchmarks/ for that.
#include "eta/containers/fixed_vector.hpp"
#include "eta/containers/ring_buffer.hpp"
#include "eta/milp/solver.hpp"
#include "eta/model/evaluator.hpp"
#include "eta/model/geometry.hpp"
#include "eta/planner/planner.hpp"
#include "eta/port/null_port.hpp"

namespace {
eta::milp::Problem<eta::Scalar, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz> g_problem;
eta::milp::Workspace<eta::Scalar, eta::kMilpMaxRows, eta::kMilpMaxCols,
                     eta::kMilpMaxNodes>
    g_workspace;
eta::RingBuffer<std::uint8_t, 64> g_rx;
eta::model::World<eta::Scalar> g_world;
eta::model::PathWorkspace<eta::Scalar> g_paths;
eta::planner::Planner<eta::planner::DefaultConfig> g_planner;  // the firmware's planner, static
volatile eta::Scalar g_sink;
volatile std::int64_t g_score;
}  // namespace

int main() {
  using eta::Scalar;
  // max x + y  s.t.  2x + 3y <= 12, 2x + y <= 6.5 (a float-representable rhs), x, y integer in [0, 10]
  auto p = g_problem.view();
  const auto x = p.add_col(0, 10, 1, eta::milp::ColType::Integer);
  const auto y = p.add_col(0, 10, 1, eta::milp::ColType::Integer);
  const eta::milp::Entry<Scalar> r0[] = {{x, 2}, {y, 3}};
  const eta::milp::Entry<Scalar> r1[] = {{x, 2}, {y, 1}};
  (void)p.add_row(r0, -eta::milp::infinity<Scalar>(), 12);
  (void)p.add_row(r1, -eta::milp::infinity<Scalar>(), Scalar(6.5));
  p.set_sense(eta::milp::Sense::Maximize);
  eta::milp::Settings<Scalar> settings;
  const eta::milp::Result<Scalar> r = eta::milp::solve(p, g_workspace.view(), settings);
  g_sink = r.objective;
  // The model: validation, a shortest path among obstacles, the exact evaluator.
  g_world.box = eta::model::Rect<Scalar>{{0, 0}, {12, 12}};
  g_world.tau = 4;
  (void)g_world.obstacles.push_back(eta::model::Rect<Scalar>{{0, 4}, {5, 6}});
  (void)g_world.robots.push_back(eta::model::Robot<Scalar>{0, {1, 3}, 2, Scalar(1.5), 4});
  (void)g_world.targets.push_back(eta::model::Target<Scalar>{0, {1, 7}, 1});
  const auto wv = eta::model::view(g_world);
  if (eta::model::validate(wv) != eta::model::WorldStatus::Ok) return 1;
  g_sink = eta::model::rectilinear_distance(g_world.robots[0].pos, g_world.targets[0].pos, g_world.box,
                                            wv.obstacles, g_paths);
  const eta::model::Point<Scalar> at[] = {{1, 7}};
  g_score = eta::model::evaluate(wv, eta::Span<const eta::model::Point<Scalar>>(at, 1),
                                 eta::model::lexicographic_weights(1, 0)).weighted;
  const eta::port::Radio radio = eta::port::null_radio();
  // One planning period of the default planner, as firmware runs it.
  if (g_planner.init(radio, eta::planner::PlannerSettings{}) != eta::Status::Ok) return 2;
  if (g_planner.begin_period(1, g_world.robots[0], g_world.box, g_world.tau) != eta::Status::Ok) return 3;
  (void)g_planner.observe_target(g_world.targets[0]);
  (void)g_planner.observe_obstacle(g_world.obstacles[0]);
  (void)g_planner.share();
  (void)g_planner.receive();
  (void)g_planner.plan();
  (void)g_planner.exchange();
  (void)g_planner.receive();
  (void)g_planner.update();
  g_sink = g_planner.next_position().x;
  std::uint8_t byte = 0;
  (void)g_rx.push(static_cast<std::uint8_t>(radio.ops->now_us(radio.ctx)));
  (void)g_rx.pop(byte);
  return static_cast<int>(r.status) + byte;
}
