// eta_sim: the paper's experiment end to end (see --help).

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "eta/detail/hash.hpp"
#include "eta/sim/report.hpp"
#include "eta/sim/run_guard.hpp"
#include "tool_support.hpp"

namespace {

const std::string kUsage = std::string(
    "usage: eta_sim [options]\n"
    "  --scenario paper|FILE   scenario (default: paper, built in; FILE in the format of sim_host/scenarios/paper.scn;\n"
    "                          generated:ROBOTS[:SEED]; random:SEED[:robots=N,width=W,height=H,obstacles=K,\n"
    "                          targets=M,layout=clustered|spread,required=R])\n"
    "  --method M              cgo|int|dir|intdir|intdirtgt|all, or a comma-separated list (default: all)\n"
    "  --steps N               planning periods (default: 5)\n"
    "  --seed S                seed of the link models (default: 1)\n"
    "  --rounds R              exchange rounds per period (default: 1)\n"
    "  --loss MODEL            bernoulli:P | burst:PGB,PBG[,LB] | distance:P | partition:A-B | delay:P | dup:P |\n"
    "                          corrupt:P; repeat the flag to combine models\n"
    "  --fault F               crash:ID@STEP | restart:ID@STEP | silent:ID@STEP | skew:ID (repeatable; ETA)\n"
    "  --auth                  authenticate every frame (SipHash-2-4 tag; ETA), a team key derived from the seed\n"
    "  --auth-key HEX          the same with this key (32 hex digits)\n"
    "  --attack A              forge:P | replay:P | spoof:ID: an attacker in range of every robot (ETA); the\n"
    "                          tables and JSON count its frames injected and accepted\n"
    "  --eta-nodes N           node limit of each ETA local MILP (default: ") + std::to_string(eta::sim::SimOptions{}.eta_nodes) + ")\n" + std::string(
    "  --cgo-nodes N           node limit of each CGO MILP (default: 300)\n"
    "  --preset P              ETA methods: default, or exploring (planner::exploring_settings(): the\n"
    "                          grid's rectangles in reach, grown by the sensing square, E of every local\n"
    "                          robot; the flags below override it)\n"
    "  --local-explored N      ETA methods: explored rectangles in each local MILP (default: the planner's, 2)\n"
    "  --explored-view V       ETA methods: closest (the stored rectangles closest to self; the default)\n"
    "                          or reach (the largest explored rectangles within self's reach, from the grid)\n"
    "  --explored-margin P     ETA methods: the local MILP's explored rectangles grown by P% of self's\n"
    "                          sensing-square half-width (default: the planner's, 0)\n"
    "  --local-explorers N     ETA methods: whose E counts in the local MILP (0: every local robot,\n"
    "                          1: self; default: the planner's, 0)\n"
    "  --search-restarts N     ETA methods: restarts of the position search where the LP bound leaves\n"
    "                          room (PlannerSettings::search_restarts, 0..32; default: the planner's, 8)\n"
    "  --search-restart-calls N  ETA methods: the first N heuristic calls of a solve may restart\n"
    "                          (PlannerSettings::search_restart_calls, 255: every call; default: the planner's, 2)\n"
    "  --cgo-reference         ETA methods: also solve CGO on every period's world and record the team\n"
    "                          objective of its plan (JSON cgo_objective), the reference for the rounds\n"
    "  --cgo-rows N            rows of MILP memory CGO may use (default: all, enough for any group of\n"
    "                          ETA_MAX_ROBOTS robots); a group that does not fit is a warning, its robots stay\n"
    "  --svg DIR               one SVG per step and method, and DIR/index.html\n"
    "  --json FILE             the results as JSON\n"
    "  --export-milp DIR       every MILP solved, in MPS (stepN_METHOD_robotID.mps, stepN_cgo_groupG.mps)\n"
    "  --record FILE           (one ETA method) every planner input and output as a C++ include, for the\n"
    "                          replay benchmark on the emulated Cortex-M4 (benchmarks/mcu)\n"
    "  --quiet                 no progress lines on stderr\n"
    "  --time-limit S          stop after the step under way once S seconds (wall clock) have passed\n"
    "  --trap-on-assert        keep eta's default assert handler (a failed check traps, as on a robot)\n"
    "                          instead of reporting it and stopping the run\n"
    "  --inject-assert STEP    (tests of the stop path) report an eta assert at the start of step STEP\n"
    "A run that stops early (an eta assert: the step it fired in is dropped; SIGINT, SIGTERM or\n"
    "--time-limit: after the step under way) prints the tables and writes the JSON of the steps it\n"
    "finished, marked partial, and exits with status 4. Invariant violations: status 3.\n");

int usage_error(const std::string& what) {
  std::cerr << "eta_sim: " << what << " (see --help)\n";
  return 2;
}

using eta::sim::tools::to_long;
using eta::sim::tools::make_dir;

}  // namespace

int main(int argc, char** argv) {
  eta::sim::install_run_guard("eta_sim");
  std::string scenario_arg = "paper", method_arg = "all", svg_dir, json_file;
  eta::sim::SimOptions opt;
  std::string loss_spec;
  bool quiet = false, auth = false, key_given = false, trap = false;
  double time_limit = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    long n = 0;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--trap-on-assert") {
      trap = true;
    } else if (a == "--time-limit") {
      char* end = nullptr;
      if (!value(v) || (time_limit = std::strtod(v.c_str(), &end), end == v.c_str() || *end != '\0') || !(time_limit > 0) ||
          time_limit > 1e9) {
        return usage_error("--time-limit needs a number of seconds > 0");
      }
    } else if (a == "--inject-assert") {
      if (!value(v) || !to_long(v, 1, 100000, n)) return usage_error("--inject-assert needs a step in [1, 100000]");
      opt.inject_assert_step = static_cast<int>(n);
    } else if (a == "--scenario") {
      if (!value(scenario_arg)) return usage_error("--scenario needs a value");
    } else if (a == "--method") {
      if (!value(method_arg)) return usage_error("--method needs a value");
    } else if (a == "--steps") {
      if (!value(v) || !to_long(v, 1, 100000, n)) return usage_error("--steps needs an integer in [1, 100000]");
      opt.steps = static_cast<int>(n);
    } else if (a == "--seed") {
      if (!value(v) || !to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return usage_error("--seed needs a non-negative integer");
      opt.seed = static_cast<std::uint64_t>(n);
    } else if (a == "--rounds") {
      if (!value(v) || !to_long(v, 1, 255, n)) return usage_error("--rounds needs an integer in [1, 255]");
      opt.rounds = static_cast<int>(n);
    } else if (a == "--eta-nodes" || a == "--cgo-nodes") {
      if (!value(v) || !to_long(v, 1, 10000000, n)) return usage_error(a + " needs an integer in [1, 10000000]");
      (a == "--eta-nodes" ? opt.eta_nodes : opt.cgo_nodes) = static_cast<std::uint32_t>(n);
    } else if (a == "--preset" || a == "--explored-view" || a == "--explored-margin" || a == "--local-explorers" || a == "--local-explored" ||
               a == "--search-restarts" || a == "--search-restart-calls") {
      std::string error = a + " needs a value";
      if (!value(v) || (eta::sim::tools::local_milp_flag(a, v, opt, error), !error.empty())) return usage_error(error);
    } else if (a == "--cgo-reference") {
      opt.cgo_reference = true;
    } else if (a == "--cgo-rows") {
      if (!value(v) || !to_long(v, 1, 65535, n)) return usage_error("--cgo-rows needs an integer in [1, 65535]");
      opt.cgo_rows = static_cast<std::uint32_t>(n);
    } else if (a == "--loss") {
      if (!value(v)) return usage_error("--loss needs a model");
      const std::string e = eta::sim::parse_loss(v, opt.loss);
      if (!e.empty()) return usage_error(e);
      loss_spec += (loss_spec.empty() ? "" : "+") + v;
    } else if (a == "--svg") {
      if (!value(svg_dir)) return usage_error("--svg needs a directory");
    } else if (a == "--json") {
      if (!value(json_file)) return usage_error("--json needs a file");
    } else if (a == "--fault") {
      if (!value(v)) return usage_error("--fault needs KIND:ID@STEP or skew:ID");
      eta::sim::Fault f;
      const std::string e = eta::sim::parse_fault(v, f);
      if (!e.empty()) return usage_error(e);
      opt.faults.push_back(f);
    } else if (a == "--auth") {
      auth = true;
    } else if (a == "--auth-key") {
      if (!value(v)) return usage_error("--auth-key needs 32 hex digits (128 bits)");
      const std::string e = eta::sim::parse_auth_key(v, opt.key);
      if (!e.empty()) return usage_error(e);
      auth = key_given = true;
    } else if (a == "--attack") {
      if (!value(v)) return usage_error("--attack needs forge:P, replay:P or spoof:ID");
      const std::string e = eta::sim::parse_attack(v, opt.attack);
      if (!e.empty()) return usage_error(e);
    } else if (a == "--record") {
      if (!value(opt.record_file)) return usage_error("--record needs a file");
    } else if (a == "--export-milp") {
      if (!value(opt.export_dir)) return usage_error("--export-milp needs a directory");
    } else {
      return usage_error("unknown option '" + a + "'");
    }
  }
  if (trap) (void)eta::set_assert_handler(nullptr);
  eta::sim::set_time_limit(time_limit);
  opt.authenticate = auth;
  if (auth && !key_given) opt.key = eta::sim::simulation_key(opt.seed);
  std::vector<eta::sim::Method> methods;
  if (method_arg == "all") {
    methods = {eta::sim::Method::Int, eta::sim::Method::Dir, eta::sim::Method::IntDir, eta::sim::Method::IntDirTgt,
               eta::sim::Method::Cgo};
  } else {  // one method, or a comma-separated list
    std::string rest = method_arg;
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string one = rest.substr(0, comma);
      eta::sim::Method m;
      if (!eta::sim::parse_method(one, m)) return usage_error("unknown method '" + one + "'");
      methods.push_back(m);
      if (comma == std::string::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  if (!opt.record_file.empty() && (methods.size() != 1 || methods[0] == eta::sim::Method::Cgo)) {
    return usage_error("--record needs one ETA method (int, dir, intdir or intdirtgt)");
  }
  eta::sim::Scenario sc;
  const std::string err = eta::sim::load_scenario_arg(scenario_arg, sc);
  if (!err.empty()) {
    std::cerr << "eta_sim: scenario " << err << "\n";
    return 2;
  }
  for (const std::string* d : {&svg_dir, &opt.export_dir}) {
    if (!d->empty() && !make_dir(*d)) {
      std::cerr << "eta_sim: cannot create directory " << *d << "\n";
      return 2;
    }
  }
  if (!quiet) opt.progress = [](const std::string& line) { std::cerr << "[eta_sim] " << line << "\n"; };
  eta::sim::RunReport report;
  report.scenario = &sc;
  report.options = opt;
  report.loss_spec = loss_spec.empty() ? "none" : loss_spec;
  eta::detail::Fnv1a64 h;
  for (auto m : methods) {
    eta::sim::MethodResult r;
    const std::string e = eta::sim::run_method(sc, m, opt, r);
    if (!e.empty()) {
      std::cerr << "eta_sim: " << eta::sim::method_name(m) << ": " << e << "\n";
      return 1;
    }
    h.mix(r.trace_hash);
    const bool stopped = r.partial;
    report.methods.push_back(std::move(r));
    if (stopped) break;  // the methods after it are not run
  }
  report.trace_hash = h.value;
  eta::sim::print_tables(report, std::cout);
  (void)eta::sim::print_warnings(report, "eta_sim", std::cerr);
  if (!json_file.empty()) {
    std::ofstream f(json_file);
    if (!f) {
      std::cerr << "eta_sim: cannot write " << json_file << "\n";
      return 1;
    }
    eta::sim::write_json(report, f);
  }
  if (!svg_dir.empty()) {
    const std::string e = eta::sim::write_svgs(report, svg_dir);
    if (!e.empty()) {
      std::cerr << "eta_sim: " << e << "\n";
      return 1;
    }
  }
  int violations = 0;
  for (const auto& m : report.methods) violations += m.violations;
  const eta::sim::MethodResult& last = report.methods.back();
  if (last.partial) {
    std::cerr << "eta_sim: the run stopped early (" << last.stop_reason << "): " << eta::sim::method_name(last.method)
              << " finished " << last.steps.size() << " of " << opt.steps << " steps"
              << (report.methods.size() < methods.size() ? ", later methods not run" : "")
              << "; the tables and JSON hold the finished steps, marked partial\n";
    return eta::sim::kExitStopped;
  }
  return violations == 0 ? 0 : 3;
}
