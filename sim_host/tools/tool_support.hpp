// Command-line pieces the host tools share: integer parsing, directories, the ports' clock, and
// the flags of a team run that eta_team and eta_node both take (eta_team hands them to every node).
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

namespace eta::sim::tools {

/// s as an integer in [lo, hi] (the whole string).
inline bool to_long(const std::string& s, long lo, long hi, long& out) {
  char* end = nullptr;
  out = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && *end == '\0' && out >= lo && out <= hi;
}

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

/// The local MILP's explored-rectangle and search flags, shared by eta_sim and eta_local_vs_cbc:
/// --preset default|exploring (planner::exploring_settings(); the other flags override it),
/// --local-explored N, --explored-view closest|reach, --explored-margin P, --local-explorers N,
/// --search-restarts N, --search-restart-calls N.
/// @return false when `flag` is none of them; else true, with `error` empty when `value` was
/// stored into opt.
inline bool local_milp_flag(const std::string& flag, const std::string& value, SimOptions& opt, std::string& error) {
  error.clear();
  if (flag == "--preset") {
    if (value == "default" || value == "exploring") {
      opt.exploring = value == "exploring";
    } else {
      error = "--preset needs default or exploring";
    }
    return true;
  }
  if (flag == "--explored-view") {
    if (value == "closest" || value == "reach") {
      opt.explored_view = value == "reach" ? 1 : 0;
    } else {
      error = "--explored-view needs closest or reach";
    }
    return true;
  }
  int* field = flag == "--local-explored"    ? &opt.local_explored
               : flag == "--explored-margin" ? &opt.explored_margin
               : flag == "--local-explorers" ? &opt.local_explorers
               : flag == "--search-restarts" ? &opt.search_restarts
               : flag == "--search-restart-calls" ? &opt.search_restart_calls
                                             : nullptr;
  if (field == nullptr) return false;
  const long most = field == &opt.search_restarts  ? long{eta::planner::kMaxSearchRestarts}
                    : field == &opt.local_explored ? static_cast<long>(eta::kMaxExplored)
                                                   : 255;
  long n = 0;
  if (to_long(value, 0, most, n)) {
    *field = static_cast<int>(n);
  } else {
    error = flag + " needs an integer in [0, " + std::to_string(most) + "]";
  }
  return true;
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
                                  "--rounds", std::to_string(opt.rounds), "--eta-nodes", std::to_string(opt.eta_nodes),
                                  "--period-ms", std::to_string(period_ms), "--udp-base",
                                  std::to_string(udp_base), "--dds-domain", std::to_string(dds_domain)};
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

/// The team flags' help; defaults come from the code.
inline std::string team_flags_usage() {
  return std::string(
    "  --scenario paper|FILE   the team's scenario (default: paper); every node reads the same one\n"
    "  --port udp|dds|m4       the network port (default: udp); m4: every robot a Cortex-M4 firmware image\n"
    "                          in QEMU on an emulated serial radio (eta_team --m4-build)\n"
    "  --method M              int|dir|intdir|intdirtgt (default: intdirtgt)\n"
    "  --steps N               periods (default: 5)\n"
    "  --rounds R              exchange rounds per period (default: 1)\n"
    "  --eta-nodes N           node limit of each local MILP (default: ") + std::to_string(eta::sim::SimOptions{}.eta_nodes) + ")\n" +
    std::string(
    "  --period-ms P           real-time period [ms] (default: 1000)\n"
    "  --udp-base PORT         UDP: the robot at scenario index j uses 127.0.0.1:PORT+j (default: 47400)\n"
    "  --dds-domain D          DDS: domain id (default: 0)\n"
    "  --no-range-gate         nodes hear every team member, not only those within radio range\n"
    "  --lockstep              phases are released by eta_team when every node is done with the last one\n"
    "                          (over the nodes' stdin/stdout, never the radio): the same frames in every\n"
    "                          phase whatever the machine's load; without it, real time (--period-ms)\n"
    "  --loss MODEL            the simulator's link models on the received frames (bernoulli, burst, dup,\n"
    "                          corrupt; repeatable), as eta_sim --loss with the same --seed\n"
    "  --seed S                seed of the link models and of the derived team key (default: 1)\n"
    "  --auth, --auth-key HEX  authenticate every frame, as eta_sim\n");
}

/// If argv[i] is a team flag, consumes it and its value (advancing i).
/// @return 1 taken, 0 not a team flag, -1 a bad or missing value (error says which).
inline int parse_team_flag(int argc, char** argv, int& i, TeamFlags& f, std::string& error) {
  const std::string a = argv[i];
  std::string v;
  auto value = [&]() {
    if (i + 1 >= argc) return false;
    v = argv[++i];
    return true;
  };
  auto bad = [&error](const std::string& e) {
    error = e;
    return -1;
  };
  long n = 0;
  if (a == "--no-range-gate") {
    f.range_gate = false;
  } else if (a == "--lockstep") {
    f.lockstep = true;
  } else if (a == "--loss") {
    if (!value()) return bad("--loss needs a model");
    const std::string e = parse_loss(v, f.opt.loss);
    if (!e.empty()) return bad(e);
    f.loss.push_back(v);
  } else if (a == "--seed") {
    if (!value() || !to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return bad("--seed needs a non-negative integer");
    f.opt.seed = static_cast<std::uint64_t>(n);
    if (f.opt.authenticate && f.auth_key.empty()) f.opt.key = simulation_key(f.opt.seed);
  } else if (a == "--auth") {
    f.opt.authenticate = true;
    if (f.auth_key.empty()) f.opt.key = simulation_key(f.opt.seed);
  } else if (a == "--auth-key") {
    if (!value()) return bad("--auth-key needs 32 hex digits (128 bits)");
    const std::string e = parse_auth_key(v, f.opt.key);
    if (!e.empty()) return bad(e);
    f.opt.authenticate = true;
    f.auth_key = v;
  } else if (a == "--scenario") {
    if (!value()) return bad("--scenario needs a value");
    f.scenario = v;
  } else if (a == "--method") {
    if (!value() || !parse_method(v, f.method_id) || f.method_id == Method::Cgo) {
      return bad("--method needs int, dir, intdir or intdirtgt");
    }
    f.method = v;
  } else if (a == "--port") {
    if (!value() || (v != "udp" && v != "dds" && v != "m4")) return bad("--port needs udp, dds or m4");
    f.port = v;
  } else if (a == "--steps") {
    if (!value() || !to_long(v, 1, 100000, n)) return bad("--steps needs an integer in [1, 100000]");
    f.opt.steps = static_cast<int>(n);
  } else if (a == "--rounds") {
    if (!value() || !to_long(v, 1, 255, n)) return bad("--rounds needs an integer in [1, 255]");
    f.opt.rounds = static_cast<int>(n);
  } else if (a == "--eta-nodes") {
    if (!value() || !to_long(v, 1, 10000000, n)) return bad("--eta-nodes needs an integer in [1, 10000000]");
    f.opt.eta_nodes = static_cast<std::uint32_t>(n);
  } else if (a == "--period-ms") {
    if (!value() || !to_long(v, 10, 3600000, f.period_ms)) return bad("--period-ms needs an integer in [10, 3600000]");
  } else if (a == "--udp-base") {
    if (!value() || !to_long(v, 1024, 65000, f.udp_base)) return bad("--udp-base needs a port in [1024, 65000]");
  } else if (a == "--dds-domain") {
    if (!value() || !to_long(v, 0, 230, f.dds_domain)) return bad("--dds-domain needs an integer in [0, 230]");
  } else {
    return 0;
  }
  return 1;
}

/// Walks the command line: team flags into f, any other flag to other(flag, value), where
/// value(v) takes the flag's argument into v; other returns "" when it took the flag, else the
/// error. --help / -h prints usage and the team flags.
/// @return "" to go on, "help" after --help, else the first error.
template <typename Other>
std::string parse_args(int argc, char** argv, TeamFlags& f, const char* usage, Other other) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage << team_flags_usage();
      return "help";
    }
    std::string error;
    const int team = parse_team_flag(argc, argv, i, f, error);
    if (team < 0) return error;
    if (team > 0) continue;
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    error = other(a, value);
    if (!error.empty()) return error;
  }
  // Real sockets apply the link models on arrival (PhaseRadio); the M4 team runs on the
  // simulator's own medium, which has them all.
  const std::string unsupported = f.port == "m4" ? "" : link_models_supported(f.opt.loss);
  if (!unsupported.empty()) return "--loss: " + unsupported;
  return "";
}

}  // namespace eta::sim::tools
