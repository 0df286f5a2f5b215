// The vocabulary of a run, shared by the simulator, the ground truth, the team launcher and the
// reports: the methods, faults and options of a run and what it records per step, per solve and
// per method.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "eta/milp/solver.hpp"
#include "eta/planner/planner.hpp"
#include "eta/sim/medium.hpp"
#include "eta/sim/scenario.hpp"
#include "eta/wire/codec.hpp"

namespace eta::sim {

enum class Method { Cgo, Int, Dir, IntDir, IntDirTgt };
const char* method_name(Method m);
bool parse_method(const std::string& s, Method& m);

/// A robot fault injected into an ETA run (--fault KIND:ID@STEP, skew:ID).
struct Fault {
  enum Kind { Crash, Restart, Silent, Skew } kind = Crash;
  std::uint16_t robot = 0;  ///< robot id
  int step = 1;             ///< first step it applies to (Restart: the step it restarts at)
};
/// Parses "crash:ID@STEP" (stops for good: no sensing, planning or radio; stays put),
/// "restart:ID@STEP" (its planner starts over with empty knowledge), "silent:ID@STEP" (plans but
/// nothing it sends is delivered), "skew:ID" (its planning round is one ahead of the team's).
std::string parse_fault(const std::string& spec, Fault& out);

/// A team key from 32 hex digits (byte 0 first). @return empty on success, else the error.
std::string parse_auth_key(const std::string& hex, wire::AuthKey& out);
/// The simulation's team key when none is given: derived from the seed (a test key, not a secret).
wire::AuthKey simulation_key(std::uint64_t seed);

/// The capacity rung every simulated robot plans in (planner::DefaultConfig, MediumConfig or
/// SmallConfig: its MILP memory and settings_for<Config>(); docs/capacity.md). Default with
/// Preset::NewGround plans in NewGroundConfig's MILP memory.
enum class Capacity : std::uint8_t { Default = 0, Medium, Small, kCount };
const char* to_string(Capacity c);

/// The planner settings a run starts from (--preset).
enum class Preset : std::uint8_t { Default = 0, NewGround, Exploring, kCount };
const char* to_string(Preset p);

struct SimOptions {
  int steps = 5;
  std::uint64_t seed = 1;
  int rounds = 1;
  LossModel loss;
  int eta_nodes = -1;              ///< ETA: node limit of each local solve (-1: the preset's tuning.solver.max_nodes)
  std::uint32_t cgo_nodes = 300;   ///< node limit of each CGO group solve
  planner::PlanningBudget budget{};  ///< ETA: PlannerSettings::budget (pivots, scorings per period; no clock)
  int local_explored = -1;         ///< ETA: PlannerSettings::local_explored (-1: the planner's default)
  int explored_view = -1;          ///< ETA: PlannerSettings::explored_view (-1: the planner's default)
  int claims = -1;                 ///< ETA: PlannerSettings::claims (-1: the preset's)
  int occupancy = -1;              ///< ETA: PlannerSettings::occupancy (-1: the preset's)
  int explored_margin = -1;        ///< ETA: PlannerSettings::explored_margin_percent (-1: the planner's default)
  int local_explorers = -1;        ///< ETA: PlannerSettings::local_explorers (-1: the planner's default)
  /// ETA: the planner settings the fields here override (PlannerSettings{}, new_ground_settings()
  /// or exploring_settings()); CGO: E as the robots' (NewGround: new ground over the group's
  /// united memory, Truth::sensed; else the cgo_explored rectangles).
  Preset preset = Preset::Default;
  Capacity capacity = Capacity::Default;  ///< ETA: the robots' planner capacity (k is the scenario's, at most the rung's)
  int search_restarts = -1;        ///< ETA: PlannerSettings::search_restarts (-1: the planner's default)
  int search_restart_calls = -1;   ///< ETA: PlannerSettings::search_restart_calls (-1: the planner's default)
  int search_stall = -1;           ///< ETA: PlannerTuning::search_stall (-1: the preset's)
  int heuristic_period = -1;       ///< ETA: tuning.solver.heuristic_period (-1: the preset's)
  int cgo_hops = 2;                ///< C in the CGO MILP: pairs within this many links (0: any)
  int cgo_explored = 4;            ///< explored rectangles the CGO MILP sees (closest to the group)
  /// ETA runs: also solve CGO on every period's world (the team's state at its start) and record
  /// the team objective of its plan (StepRecord::cgo_objective): the centralized reference the
  /// exchange rounds are measured against. Does not change the ETA run.
  bool cgo_reference = false;
  /// Rows of CGO's MILP memory a group solve may use (0: all; it holds any group of ETA_MAX_ROBOTS
  /// robots with C over 2 links): a smaller central computer, whose overflow is reported.
  std::uint32_t cgo_rows = 0;
  std::string export_dir;          ///< non-empty: write every MILP solved, in MPS
  std::vector<Fault> faults;
  bool authenticate = false;  ///< ETA: every frame authenticated under `key` (--auth)
  wire::AuthKey key{};        ///< the team's key (--auth-key, or one derived from the seed)
  Attack attack;              ///< ETA: an attacker on the medium (--attack)
  std::string record_file;         ///< non-empty (ETA): write every planner's inputs and outputs as a
                                   ///< C++ include for replay on the MCU (benchmarks/mcu)
  std::function<void(const std::string&)> progress;  ///< per-step line (nullptr: quiet)
  /// ETA runs (planners in this process): each plan() solve is solved again on its local world
  /// (PlannerCore::local_world(), planner::solve_local_world()) with the robot's PlannerTuning as
  /// this changes it, without a period budget, in memory of its own: GroupSolve::compare. The run
  /// itself does not change. nullptr: no second solve.
  std::function<void(planner::PlannerTuning&)> compare_tuning;
  /// Tests of the stop path only: report an eta assert at the start of this step (0: never).
  int inject_assert_step = 0;
};

struct StepRecord {
  int step = 0;
  int covered = 0;
  int known = 0;                 ///< targets some robot senses at the start of the step
  std::int64_t objective = 0;    ///< exact evaluator, whole team, known targets, lexicographic
  int connected = 0;             ///< robot pairs connected through the link graph at the end
  int apart = 0;                 ///< robot pairs whose sensing discs do not overlap at the end (term A)
  double explored_area = 0;      ///< area any robot's sensing square has covered so far (Truth::swept) [m^2]
  int outside = 0;               ///< robot-rectangle pairs with the robot outside an explored rectangle (term E)
  /// ETA: the team objective (exact evaluator, this step's world) of the planned positions after
  /// plan() (index 0) and after each exchange round r (index r): does the exchange converge?
  /// Empty when the team is larger than one model world.
  std::vector<std::int64_t> round_objective;
  /// ETA with SimOptions::cgo_reference: the team objective of CGO's plan for the same world
  /// (-1: not computed).
  std::int64_t cgo_objective = -1;
  int violations = 0;
  int conflicts = 0;             ///< claims beyond a target's requirement
  int blocked = 0;               ///< planned moves cut short by an obstacle the robot did not know
  std::vector<Point2d> before, after;  ///< robot positions
  std::vector<Point2d> target_pos;     ///< at the end of the step (targets existing then)
  std::vector<int> target_id, target_required;
  std::vector<bool> target_known, target_covered;
  std::vector<Rect2d> explored;       ///< union known to the team after the step (for pictures)
  std::vector<bool> obstacle_known;
  std::vector<double> plan_us;   ///< per robot (ETA) or per group (CGO)
  /// Solves without an answer (milp::has_solution false: e.g. capacity_exceeded): CGO groups or
  /// ETA planner calls whose robots therefore stayed where they were (or kept their plan).
  int unsolved = 0;
};

struct GroupSolve {
  int step = 0, group = 0, robots = 0;
  int round = 0;  ///< ETA: 0 for plan()'s solve, r for a re-solve in update() of exchange round r
  milp::MilpStatus status = milp::MilpStatus::InvalidInput;
  double objective = 0, bound = 0, gap = 0, time_us = 0;
  std::int64_t alpha = 0;  ///< the objective's weight of one covered target (T)
  std::uint32_t nodes = 0, pivots = 0, rows = 0, cols = 0, binaries = 0, binaries_naive = 0;
  std::vector<std::uint16_t> robot_ids;  ///< the robots whose positions it decided (ETA: the planning robot)
  std::uint32_t period_scorings = 0;  ///< ETA: position-search scorings of the robot's period so far
  /// ETA plan() solves with SimOptions::compare_tuning: the same local MILP solved with the
  /// changed tuning (status InvalidInput and the rest 0 when it was not solved).
  struct Compare {
    bool solved = false;
    milp::MilpStatus status = milp::MilpStatus::InvalidInput;
    double objective = 0;
    std::uint32_t nodes = 0, pivots = 0, scorings = 0;
  } compare;
};

struct MethodResult {
  Method method = Method::Cgo;
  std::vector<StepRecord> steps;
  /// ETA: each robot's planning time per period (plan() + update()); CGO: the team's per period
  /// (every group solve of the period) [us]
  std::vector<double> plan_us;
  std::vector<GroupSolve> solves;  ///< every MILP solved (ETA: plan() and update() solves; CGO: groups)
  std::vector<std::string> warnings;  ///< one line per solve without an answer (see StepRecord::unsolved)
  int violations = 0, conflicts = 0, blocked = 0;
  double frames_per_robot_period = 0, bytes_per_robot_period = 0;
  std::size_t max_frame_bytes = 0;
  LinkStats link_total;
  std::map<std::pair<std::uint16_t, std::uint16_t>, LinkStats> links;
  std::uint64_t frames_dropped[static_cast<std::size_t>(wire::Drop::kCount)] = {};  ///< by reason, all robots
  std::uint64_t shrinks = 0;               ///< ETA: items left out of local MILPs to fit (planner telemetry)
  std::uint64_t factorizations = 0, forced_factorizations = 0;  ///< ETA: basis factorizations, all robots
  std::uint64_t factor_peak = 0;           ///< ETA: peak factor pool use of any robot [entries]
  std::vector<std::uint64_t> robot_frames_sent, robot_frames_received;  ///< ETA: per robot (scenario order)
  std::uint64_t attack_injected = 0;  ///< ETA: attacker frames put into inboxes
  std::uint64_t attack_accepted = 0;  ///< ETA: of those, frames a planner accepted
  /// ETA: what the planners' full stores did, summed over the robots (planner::OverflowCounts);
  /// CGO: cgo_targets_left_out / cgo_obstacles_left_out and cgo_groups_split below.
  planner::OverflowCounts overflow;
  std::uint64_t cgo_targets_left_out = 0;    ///< CGO: known targets beyond a group MILP's capacity (farthest left out)
  std::uint64_t cgo_obstacles_left_out = 0;  ///< CGO: known obstacles beyond a group MILP's capacity (farthest left out)
  std::uint64_t cgo_groups_split = 0;        ///< CGO: groups larger than ETA_MAX_ROBOTS, solved in parts
  std::uint64_t trace_hash = 0;
  /// The run stopped before its last step (run_guard.hpp): `steps` holds the finished ones.
  bool partial = false;
  std::string stop_reason;  ///< why (partial only): "assert: CODE at FILE:LINE", "signal", "time_limit"
};

double median(std::vector<double> v);

}  // namespace eta::sim
