// Simulator scenarios: a small line-based text format, and the paper's experiment built in.
//
//   eta-scenario 1                       first line, format version
//   box X0 Y0 X1 Y1                      the environment [m]
//   tau SECONDS                          planning period
//   k N                                  neighbours per robot (at most the compile-time k)
//   weights auto | ALPHA BETA GAMMA DELTA
//   obstacle X0 Y0 X1 Y1                 lower-left, upper-right [m]
//   explored X0 Y0 X1 Y1                 initially explored rectangle
//   robot ID X Y SPEED SENSING COMM      [m], [m/s]
//   target ID REQUIRED SPEED APPEAR LEAVE X Y [X Y ...]
//        exists in steps APPEAR .. LEAVE-1 (steps count from 1; LEAVE "-": never leaves), moving
//        along the waypoints at SPEED [m/s] from the start of step APPEAR and staying at the last
//        one; REQUIRED robots cover it
// '#' starts a comment; blank lines are ignored. Errors name the line.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "eta/model/evaluator.hpp"
#include "eta/model/world.hpp"

namespace eta::sim {

/// Ground truth is double precision: a position [m], an axis-aligned rectangle [m].
using Point2d = model::Point<double>;
using Rect2d = model::Rect<double>;

struct ScenarioRobot {
  std::uint16_t id = 0;
  Point2d start;
  double speed = 0, sensing = 0, comm = 0;
};

struct ScenarioTarget {
  std::uint8_t id = 0;
  std::uint8_t required = 1;
  double speed = 0;          ///< [m/s]
  int appear = 1;            ///< first step it exists (steps count from 1)
  int leave = -1;            ///< first step it no longer exists (-1: never)
  std::vector<Point2d> path;       ///< waypoints, at least one
  bool exists(int step) const { return step >= appear && (leave < 0 || step < leave); }
  /// Position at `time` seconds after the start (step s begins at time (s - 1) tau).
  Point2d at(double time, double tau) const;
};

struct Scenario {
  std::string name = "unnamed";
  Rect2d box{{0, 0}, {12, 12}};
  double tau = 4;
  int k = 4;
  model::Weights weights{};  ///< all zero: lexicographic
  std::vector<Rect2d> obstacles;
  std::vector<Rect2d> explored;
  std::vector<ScenarioRobot> robots;
  std::vector<ScenarioTarget> targets;
};

/// Parses text. @return empty on success, else "line N: what is wrong".
std::string parse_scenario(const std::string& text, Scenario& out);
/// Reads and parses a file. @return empty on success, else the error (with the file name).
std::string load_scenario(const std::string& path, Scenario& out);
/// The paper's experiment (section VI) with the invented parameters marked as such; the same
/// text as sim_host/scenarios/paper.scn.
const char* paper_scenario_text();
/// "paper" (the built-in scenario), "generated:ROBOTS[:SEED]" (generated_scenario),
/// "random:SEED[:key=value,...]" (random_scenario_arg) or a file name: the --scenario argument
/// of the tools.
std::string load_scenario_arg(const std::string& arg, Scenario& out);
/// A generated scenario of constant density for scaling runs: `robots` robots in a square whose
/// area grows with them (the paper's 144 m^2 per 8 robots), one 2 x 2 obstacle per 8 robots
/// (at most ETA_MAX_OBSTACLES), 3 targets per 4 robots on random two-waypoint paths (at most 32:
/// more than a planner's store from 22 robots on),
/// robots placed on a grid in small linked clusters; deterministic in `seed`.
Scenario generated_scenario(std::size_t robots, std::uint64_t seed);
/// What random_scenario() draws; a value left at -1 is drawn from the seed (in brackets).
struct RandomScenarioOptions {
  int robots = -1;      ///< [8, 12]
  double width = -1;    ///< box width [m] [13, 26]
  double height = -1;   ///< box height [m] [13, 28]
  int obstacles = -1;   ///< 2 x 2 .. 3 x 3 m, apart from each other [0, 3]
  int targets = -1;     ///< moving along two random waypoints [4, 10]
  int layout = -1;      ///< 0: robots start clustered in a corner, 1: spread over the box [0, 1]
  int required = -1;    ///< the most robots a target needs (each target 1..required) [1, 2]
  int explored = 0;     ///< initially explored 1..2 m squares anywhere in the box [0]
  bool churn = false;   ///< targets appear in steps 1..20 and leave 5..30 steps later [never leave]
};
/// A scenario for quality runs, deterministic in `seed`: the cases of the allocation-quality
/// issue (clustered or spread starts, 0-3 obstacles, 4-10 moving targets, requirement 1-2) with
/// speed, sensing 1-2 m/s or m, radio range 4 m, period 4 s, k = 4; every robot starts in the box
/// and outside every obstacle. @return empty, or why the options cannot make one.
std::string random_scenario(std::uint64_t seed, const RandomScenarioOptions& options, Scenario& out);
/// Parses "SEED[:key=value,...]" (keys: robots, width, height, obstacles (0..256), targets
/// (0..255), layout clustered|spread, required, explored (0..256), churn 0|1) into
/// random_scenario(): more targets, obstacles or explored squares than the planners' stores hold
/// are allowed (the world-stress suite). @return empty, or the error.
std::string random_scenario_arg(const std::string& spec, Scenario& out);
/// Writes s in the format above (round-trips through parse_scenario).
std::string format_scenario(const Scenario& s);

}  // namespace eta::sim
