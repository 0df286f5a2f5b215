// Ground truth of a run, shared by the simulator (all robots in one process) and eta_node (one
// robot per process, each computing the same truth from the shared scenario file): robot
// positions, what each robot senses, true-path motion, the explored record and the per-step
// metrics. Positions are doubles; planners see them as eta::Scalar.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eta/model/explored.hpp"
#include "eta/model/heuristic.hpp"
#include "eta/model/geometry.hpp"
#include "eta/planner/planner.hpp"
#include "eta/sim/scenario.hpp"
#include "eta/sim/run.hpp"

namespace eta::sim {

/// A robot's planner memory in a host process (host: megabytes are fine).
template <std::size_t Rows, std::size_t Cols, std::size_t Nnz, std::size_t Nodes>
struct LocalMemory {
  milp::Problem<Scalar, Rows, Cols, Nnz> problem;
  milp::Workspace<Scalar, Rows, Cols, Nnz, Nodes> workspace;
  model::PathWorkspace<Scalar> paths;
  model::StartWorkspace<Scalar, Cols, Nnz> start;
  planner::PlannerMemory view() {
    return planner::PlannerMemory{problem.view(), workspace.view(), &paths, start.view()};
  }
};
/// Cells per side of each simulated robot's explored grid (ExploredView::Reach; DefaultConfig has none).
inline constexpr std::size_t kSimGrid = 64;
/// The new-ground term's grid (planner::NewGroundConfig's); CGO's new-ground memory
/// (Truth::sensed) has the same cells.
using planner::kNewGroundGrid;
static_assert(kNewGroundGrid <= kSimGrid, "one storage serves both");
/// A robot's grid view for settings ps in kSimGrid storage: kSimGrid cells for ExploredView::Reach,
/// kNewGroundGrid for Exploration::NewGround (Reach wins when both), none read otherwise.
std::size_t grid_cells(const planner::PlannerSettings& ps);
/// What Planner<DefaultConfig> has on the MCU: every simulated robot plans in that capacity
/// (plus its own kSimGrid explored grid, which the default ExploredView does not read).
template <typename Cfg>
using MemoryFor = LocalMemory<Cfg::kRows, Cfg::kCols, Cfg::kNnz, Cfg::kNodes>;
using RobotMemory = MemoryFor<planner::DefaultConfig>;

/// The planner's solves so far that gave no answer (milp::has_solution false), from its telemetry.
std::uint32_t solves_without_answer(const planner::Telemetry& t);

double dist(const Point2d& a, const Point2d& b);
double dist_to_rect(const Point2d& p, const Rect2d& r);
model::Point<Scalar> to_scalar(const Point2d& p);
model::Rect<Scalar> to_scalar(const Rect2d& r);
Point2d to_double(const model::Point<Scalar>& p);

struct Truth {
  const Scenario& s;
  std::vector<Point2d> pos;
  std::vector<std::vector<bool>> knows_obstacle;   ///< [robot][obstacle]
  std::vector<model::World<double, 1>> explored;   ///< per robot: its explored rectangles (bounded)
  /// Per robot: the ages of what it sensed itself (the scenario's explored rectangles, its start
  /// and every end position; one period older at each mark_explored()): CGO's new-ground memory.
  std::vector<model::ExploredGrid<Scalar, kSimGrid>> sensed;
  model::GridView<Scalar> sensed_view(std::size_t i);  ///< robot i's, kNewGroundGrid cells
  model::PathWorkspace<double> paths;
  /// Ground truth of the area explored: a raster of the box (cell side `cell` m, at most 2,000
  /// cells a side) marking every cell whose centre any robot's sensing square has covered (the
  /// scenario's explored rectangles, every start and every end position): unbounded, unlike the
  /// robots' own stores. Its area: swept_cells * cell^2.
  double cell = 0.1;
  std::size_t grid_w = 0, grid_h = 0, swept_cells = 0;
  std::vector<std::uint8_t> swept;
  explicit Truth(const Scenario& sc);
  void sweep(const Rect2d& r);
  double budget(std::size_t i) const { return s.robots[i].speed * s.tau; }
  /// The obstacles a path of length <= reach from `from` can meet (those meeting the square
  /// from +- reach): the exact path search, which holds ETA_MAX_OBSTACLES, sees only these, so
  /// a world may hold any number. More than it holds near one robot sets `paths_overfull` (the
  /// simulator then stops the run with that error) and gives none.
  Span<const Rect2d> obstacles_near(const Point2d& from, double reach);
  bool paths_overfull = false;
  std::vector<Rect2d> near_;  ///< obstacles_near()'s result
  /// Robot i senses target t at the start of step (targets at (step - 1) tau).
  bool senses(std::size_t i, const ScenarioTarget& t, int step) const;
  void sense_obstacles(std::size_t i);
  /// Adds the square inscribed in robot i's sensing disc at its position to its explored record
  /// (and to the swept raster).
  void mark_explored(std::size_t i);
  /// Moves robot i to `plan` if a true rectilinear path within its budget exists. Otherwise
  /// (an obstacle it did not know is in the way) it goes along the straight segment towards
  /// the plan as far as it can without entering any obstacle. @return false in that case.
  bool move(std::size_t i, const Point2d& plan);
  /// Invariant violations of robot i's move from `before`: outside the box, inside an obstacle,
  /// over the speed budget.
  int violations(std::size_t i, const Point2d& before);
};

/// Euclidean distance [m] from p to the L1 disc of radius r around c (0 inside it).
double dist_to_l1_disc(const Point2d& p, const Point2d& c, double r);
/// The most target-periods any planner could know in steps 1..steps: a target counts in a step
/// when it exists and some robot could sense it there (Truth::senses()) from a point within
/// (step - 1) motion budgets (L1, Truth::budget()) of its start. Obstacles, the box and the
/// other targets are ignored and one robot may count for many targets, so no run knows more
/// (quality.py's "known ceiling").
long reachable_target_periods(const Scenario& s, int steps);

/// Metrics of the configuration after step `step` (targets at step * tau, the end of the step),
/// with tr.pos the positions after the move. known[k]: target k sensed by someone this step.
void score_step(Truth& tr, int step, const std::vector<bool>& known, StepRecord& rec);
/// The exact evaluator's lexicographic objective (and C) of the whole team at positions `at`,
/// in step `step`'s world (known targets, the team's explored union). @return false when the
/// team is larger than one model world (ETA_MAX_ROBOTS).
bool team_objective(const Truth& tr, int step, const std::vector<bool>& known, const std::vector<Point2d>& at,
                    std::int64_t* objective, int* connected);

/// The group's united new-ground memory (each cell's youngest age among members' Truth::sensed),
/// in out's storage. @return its view (kNewGroundGrid cells).
model::GridView<Scalar> unite_sensed(const Truth& tr, const std::vector<std::size_t>& members, model::ExploredGrid<Scalar, kSimGrid>& out);

/// Claims beyond each target's requirement, from how many robots claim each target id.
int claim_conflicts(const Scenario& s, const std::map<int, int>& claimers);

/// The planner settings of an ETA method (not Cgo) under options o.
planner::PlannerSettings planner_settings(const Scenario& s, Method m, const SimOptions& o);

/// What a robot observed. The values are those of the planner recording (Recording::Obs, read by
/// benchmarks/mcu/bench_planner.cpp).
enum class ObservationKind : int { Target = 1, Obstacle = 2, Explored = 3 };
/// Called with each observation a robot makes: a target (x0, y0: its position; id, required),
/// an obstacle or an explored rectangle (x0, y0, x1, y1: its corners).
using ObservationHook =
    std::function<void(ObservationKind kind, int id, int required, double x0, double y0, double x1, double y1)>;

class RemoteRobot;  // simulator.hpp

/// Robot i's start of step: senses obstacles, begin_period(round) at its true position, the
/// initial explored area at step 1, the targets and obstacles it senses now. Sets known[k] for
/// each target it senses. Planner: planner::PlannerCore or RemoteRobot. @return empty, else why
/// the planner refused.
template <typename Planner>
std::string begin_robot_period(Truth& tr, std::size_t i, int step, std::uint16_t round, Planner& p,
                               std::vector<bool>& known, const ObservationHook& hook = nullptr);

}  // namespace eta::sim
