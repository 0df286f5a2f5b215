// Command-line pieces the host tools share (on cli.hpp): directories, the ports' clock, the local
// MILP's flags, and the flags of a team run that eta_team and eta_node both take (eta_team hands
// them to every node).
#pragma once
#include <sys/stat.h>
#include <time.h>

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "eta/sim/simulator.hpp"
#include "eta/sim/team.hpp"
#include "cli.hpp"

namespace eta::sim::tools {

using cli::to_long;

/// Creates directory d unless it exists. @return false if it cannot, or d is not a directory.
inline bool make_dir(const std::string& d) {
  struct stat st {};
  if (stat(d.c_str(), &st) == 0) return S_ISDIR(st.st_mode);
  return mkdir(d.c_str(), 0755) == 0;
}

/// CLOCK_MONOTONIC [us]: the clock of the network ports, one for every process on a machine.
inline std::uint64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

/// The local MILP's explored-rectangle, search and budget flags, shared by eta_sim and
/// eta_local_vs_cbc: --preset default|exploring (planner::exploring_settings(); the other flags
/// override it), --capacity, --claims, --local-explored, --explored-view, --explored-margin, --local-explorers,
/// --search-restarts, --search-restart-calls, --search-stall, --heuristic-period, --budget-pivots,
/// --budget-scorings.
inline void add_local_milp_options(cli::CommandLine& cl, SimOptions& opt) {
  const planner::PlannerSettings planner;
  const auto d = [](long v) { return " (default: the planner's, " + std::to_string(v) + ")"; };
  cl.value("--preset", "ETA methods and CGO: default (the paper's E: the explored rectangles a robot ends outside of), "
           "new-ground (planner::new_ground_settings(): E rewards what an end position newly senses, by the ground's age, "
           "and CGO uses the same E over the group's united memory) or exploring (planner::exploring_settings(): the paper's "
           "E over the grid's rectangles in reach, grown by the sensing square); the flags below override it",
           "--preset needs default, new-ground or exploring", [&opt](const std::string& v) {
             for (std::uint8_t p = 0; p < static_cast<std::uint8_t>(Preset::kCount); ++p) {
               if (v == to_string(static_cast<Preset>(p))) {
                 opt.preset = static_cast<Preset>(p);
                 return std::string();
               }
             }
             return std::string("--preset needs default, new-ground or exploring");
           }, "P");
  cl.value("--capacity", "ETA methods: the robots' planner capacity: default (planner::DefaultConfig), medium or small "
           "(MediumConfig, SmallConfig: their MILP memory and settings_for<Config>(); docs/capacity.md)",
           "--capacity needs default, medium or small", [&opt](const std::string& v) {
             for (std::uint8_t c = 0; c < static_cast<std::uint8_t>(Capacity::kCount); ++c) {
               if (v == to_string(static_cast<Capacity>(c))) {
                 opt.capacity = static_cast<Capacity>(c);
                 return std::string();
               }
             }
             return std::string("--capacity needs default, medium or small");
           }, "C");
  // Two-word options: the words in the order of the enum's values (ExploredView, Claims, Occupancy).
  static_assert(static_cast<int>(planner::ExploredView::Reach) == 1 && static_cast<int>(planner::Claims::Heard) == 1 &&
                static_cast<int>(planner::Occupancy::Present) == 1);
  cl.choice("--explored-view", &opt.explored_view, "closest", "reach",
            "ETA methods: closest (the stored rectangles closest to self; the default) or reach (the largest explored "
            "rectangles within self's reach, from the grid)", "V");
  cl.choice("--claims", &opt.claims, "neighbours", "heard",
            "ETA methods: whose target claims target assignment counts: neighbours (the k neighbours', the paper's; the "
            "default) or heard (every peer heard; new-ground's; docs/planner.md)", "WHOSE");
  cl.choice("--occupancy", &opt.occupancy, "intentions", "present",
            "ETA methods: where update() scores a neighbour: intentions (at its intention only, the paper's; the "
            "default) or present (a moving neighbour also where it is now; new-ground's; docs/planner.md)", "WHERE");
  cl.integer("--local-explored", &opt.local_explored, 0, static_cast<long>(kMaxExplored),
             "ETA methods: explored rectangles in each local MILP" + d(planner.local_explored));
  cl.integer("--explored-margin", &opt.explored_margin, 0, 255,
             "ETA methods: the local MILP's explored rectangles grown by P% of self's sensing-square half-width" +
                 d(planner.explored_margin_percent));
  cl.integer("--local-explorers", &opt.local_explorers, 0, 255,
             "ETA methods: whose E counts in the local MILP (0: every local robot, 1: self)" + d(planner.local_explorers));
  cl.integer("--search-restarts", &opt.search_restarts, 0, long{planner::kMaxSearchRestarts},
             "ETA methods: restarts of the position search where the LP bound leaves room (PlannerTuning::search_restarts)" +
                 d(planner.tuning.search_restarts));
  cl.integer("--search-restart-calls", &opt.search_restart_calls, 0, 255,
             "ETA methods: the first N heuristic calls of a solve may restart (PlannerTuning::search_restart_calls, 255: "
             "every call)" + d(planner.tuning.search_restart_calls));
  cl.integer("--search-stall", &opt.search_stall, 0, 100000000,
             "ETA methods: a restart's descent ends after this many scorings without a kept move (PlannerTuning::"
             "search_stall, 0: at its allowance)" + d(planner.tuning.search_stall));
  cl.integer("--heuristic-period", &opt.heuristic_period, 1, 100000000,
             "ETA methods: the position search at the root and every N-th node (tuning.solver.heuristic_period)" +
                 d(planner.tuning.solver.heuristic_period));
  cl.integer("--budget-pivots", &opt.budget.pivots, 0, 0x7FFFFFFFL,
             "ETA methods: PlanningBudget::pivots, simplex pivots per robot and period (default: 0, unbounded)");
  cl.integer("--budget-scorings", &opt.budget.scorings, 0, 0x7FFFFFFFL,
             "ETA methods: PlanningBudget::scorings, position-search scorings per robot and period (default: 0, unbounded)");
}

struct TeamFlags {
  std::string scenario = "paper", port = "udp", method = "intdirtgt";
  Method method_id = Method::IntDirTgt;  ///< `method`, parsed
  SimOptions opt;  ///< steps, rounds, eta_nodes
  long period_ms = 1000, udp_base = 47400, dds_domain = 0;
  bool range_gate = true;
  bool lockstep = false;              ///< phases released by the launcher, not the clock
  std::vector<std::string> loss;      ///< --loss specs (parsed into opt.loss)
  std::string auth_key;               ///< --auth-key HEX ("" with --auth: the key derived from the seed)

  /// The same flags as arguments (what eta_team passes to each node).
  std::vector<std::string> args() const {
    std::vector<std::string> a = {"--scenario", scenario, "--port", port, "--method", method, "--steps", std::to_string(opt.steps),
                                  "--rounds", std::to_string(opt.rounds), "--period-ms", std::to_string(period_ms), "--udp-base",
                                  std::to_string(udp_base), "--dds-domain", std::to_string(dds_domain)};
    if (opt.eta_nodes >= 0) {
      a.push_back("--eta-nodes");
      a.push_back(std::to_string(opt.eta_nodes));
    }
    if (!range_gate) a.push_back("--no-range-gate");
    if (lockstep) a.push_back("--lockstep");
    for (const std::string& l : loss) {
      a.push_back("--loss");
      a.push_back(l);
    }
    a.push_back("--seed");
    a.push_back(std::to_string(opt.seed));
    if (opt.authenticate) {
      a.push_back(auth_key.empty() ? "--auth" : "--auth-key");
      if (!auth_key.empty()) a.push_back(auth_key);
    }
    return a;
  }
};

/// What --eta-nodes defaults to: the node limit of the preset's settings.
inline std::string preset_nodes() {
  return "the preset's: PlannerTuning's " + std::to_string(planner::PlannerSettings{}.tuning.solver.max_nodes) +
         ", new ground's " + std::to_string(planner::new_ground_settings().tuning.solver.max_nodes);
}

/// The team flags (TeamFlags) on a command line.
inline void add_team_options(cli::CommandLine& cl, TeamFlags& f) {
  cl.text("--scenario", &f.scenario, "the team's scenario (default: paper); every node reads the same one",
          "--scenario needs a value", "SCENARIO");
  cl.value("--port", "the network port: udp (default), dds, or m4: every robot a Cortex-M4 firmware image in QEMU on an "
           "emulated serial radio (eta_team --m4-build)",
           "--port needs udp, dds or m4", [&f](const std::string& v) {
             if (v != "udp" && v != "dds" && v != "m4") return std::string("--port needs udp, dds or m4");
             f.port = v;
             return std::string();
           }, "PORT");
  cl.value("--method", "int|dir|intdir|intdirtgt (default: intdirtgt)", "--method needs int, dir, intdir or intdirtgt",
           [&f](const std::string& v) {
             if (!parse_method(v, f.method_id) || f.method_id == Method::Cgo) {
               return std::string("--method needs int, dir, intdir or intdirtgt");
             }
             f.method = v;
             return std::string();
           }, "M");
  cl.integer("--steps", &f.opt.steps, 1, 100000, "periods (default: " + std::to_string(f.opt.steps) + ")");
  cl.integer("--rounds", &f.opt.rounds, 1, 255, "exchange rounds per period (default: " + std::to_string(f.opt.rounds) + ")");
  cl.integer("--eta-nodes", &f.opt.eta_nodes, 1, 10000000,
             "node limit of each local MILP (default: PlannerTuning's, " +
                 std::to_string(planner::PlannerSettings{}.tuning.solver.max_nodes) + ")");
  cl.integer("--period-ms", &f.period_ms, 10, 3600000, "real-time period [ms] (default: " + std::to_string(f.period_ms) + ")");
  cl.integer("--udp-base", &f.udp_base, 1024, 65000,
             "UDP: the robot at scenario index j uses 127.0.0.1:PORT+j (default: " + std::to_string(f.udp_base) + ")", "a port");
  cl.integer("--dds-domain", &f.dds_domain, 0, 230, "DDS: domain id (default: " + std::to_string(f.dds_domain) + ")");
  cl.flag("--no-range-gate", "nodes hear every team member, not only those within radio range", [&f]() { f.range_gate = false; });
  cl.flag("--lockstep", &f.lockstep, "phases released by eta_team when every node is done (any machine load), not by the clock");
  cl.repeated("--loss", "bernoulli:P | burst:PGB,PBG[,LB] | distance:P | partition:A-B | delay:P | dup:P | corrupt:P; "
              "the models combine",
              "--loss needs a model", [&f](const std::string& v) {
                const std::string e = parse_loss(v, f.opt.loss);
                if (e.empty()) f.loss.push_back(v);
                return e;
              }, "MODEL");
  cl.value("--seed", "seed of the link models (default: 1)", "--seed needs a non-negative integer", [&f](const std::string& v) {
    long n = 0;
    if (!cli::to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return std::string("--seed needs a non-negative integer");
    f.opt.seed = static_cast<std::uint64_t>(n);
    if (f.opt.authenticate && f.auth_key.empty()) f.opt.key = simulation_key(f.opt.seed);
    return std::string();
  }, "S");
  cl.flag("--auth", "authenticate every frame (SipHash-2-4 tag), a team key derived from the seed", [&f]() {
    f.opt.authenticate = true;
    if (f.auth_key.empty()) f.opt.key = simulation_key(f.opt.seed);
  });
  cl.value("--auth-key", "the same with this key (32 hex digits)", "--auth-key needs 32 hex digits (128 bits)",
           [&f](const std::string& v) {
             const std::string e = parse_auth_key(v, f.opt.key);
             if (!e.empty()) return e;
             f.opt.authenticate = true;
             f.auth_key = v;
             return std::string();
           }, "HEX");
}

/// What the team flags cannot say alone: real sockets apply the link models on arrival
/// (PhaseRadio), the M4 team runs on the simulator's own medium, which has them all.
/// @return "" when they are consistent, else the error.
inline std::string check_team_flags(const TeamFlags& f) {
  const std::string unsupported = f.port == "m4" ? "" : link_models_supported(f.opt.loss);
  return unsupported.empty() ? "" : "--loss: " + unsupported;
}

}  // namespace eta::sim::tools
