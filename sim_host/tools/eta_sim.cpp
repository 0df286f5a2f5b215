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
  eta::sim::cli::CommandLine cl("eta_sim", "eta_sim: runs the ETA methods and CGO on a scenario and prints the paper's tables");
  cl.text("--scenario", &scenario_arg,
          "paper (the default, built in), FILE (the format of sim_host/scenarios/paper.scn), generated:ROBOTS[:SEED] or "
          "random:SEED[:robots=N,width=W,height=H,obstacles=K,targets=M,layout=clustered|spread,required=R,explored=N,churn=1]",
          "--scenario needs a value", "SCENARIO");
  cl.text("--method", &method_arg, "cgo|int|dir|intdir|intdirtgt|all, or a comma-separated list (default: all)",
          "--method needs a value", "M");
  cl.integer("--steps", &opt.steps, 1, 100000, "planning periods (default: " + std::to_string(opt.steps) + ")");
  cl.value("--seed", "seed of the link models (default: 1)", "--seed needs a non-negative integer", [&opt](const std::string& v) {
    long n = 0;
    if (!to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return std::string("--seed needs a non-negative integer");
    opt.seed = static_cast<std::uint64_t>(n);
    return std::string();
  }, "S");
  cl.integer("--rounds", &opt.rounds, 1, 255, "exchange rounds per period (default: " + std::to_string(opt.rounds) + ")");
  cl.repeated("--loss", "bernoulli:P | burst:PGB,PBG[,LB] | distance:P | partition:A-B | delay:P | dup:P | corrupt:P; the "
              "models combine",
              "--loss needs a model", [&](const std::string& v) {
                const std::string e = eta::sim::parse_loss(v, opt.loss);
                if (e.empty()) loss_spec += (loss_spec.empty() ? "" : "+") + v;
                return e;
              }, "MODEL");
  cl.repeated("--fault", "crash:ID@STEP | restart:ID@STEP | silent:ID@STEP | skew:ID (ETA)",
              "--fault needs KIND:ID@STEP or skew:ID", [&opt](const std::string& v) {
                eta::sim::Fault f;
                const std::string e = eta::sim::parse_fault(v, f);
                if (e.empty()) opt.faults.push_back(f);
                return e;
              }, "F");
  cl.flag("--auth", &auth, "authenticate every frame (SipHash-2-4 tag; ETA), a team key derived from the seed");
  cl.value("--auth-key", "the same with this key (32 hex digits)", "--auth-key needs 32 hex digits (128 bits)",
           [&](const std::string& v) {
             const std::string e = eta::sim::parse_auth_key(v, opt.key);
             if (e.empty()) key_given = true;
             return e;
           }, "HEX");
  cl.value("--attack", "forge:P | replay:P | spoof:ID: an attacker in range of every robot (ETA); the tables and JSON count "
           "its frames injected and accepted",
           "--attack needs forge:P, replay:P or spoof:ID",
           [&opt](const std::string& v) { return eta::sim::parse_attack(v, opt.attack); }, "A");
  cl.integer("--eta-nodes", &opt.eta_nodes, 1, 10000000,
             "node limit of each ETA local MILP (default: PlannerTuning's, " + std::to_string(opt.eta_nodes) + ")");
  cl.integer("--cgo-nodes", &opt.cgo_nodes, 1, 10000000,
             "node limit of each CGO MILP (default: " + std::to_string(opt.cgo_nodes) + ")");
  eta::sim::tools::add_local_milp_options(cl, opt);
  cl.flag("--cgo-reference", &opt.cgo_reference,
          "ETA methods: also solve CGO on every period's world and record the team objective of its plan (JSON "
          "cgo_objective), the reference for the rounds");
  cl.integer("--cgo-rows", &opt.cgo_rows, 1, 65535,
             "rows of MILP memory CGO may use (default: all, enough for any group of ETA_MAX_ROBOTS robots); a group "
             "that does not fit is a warning, its robots stay");
  cl.text("--svg", &svg_dir, "one SVG per step and method, and DIR/index.html", "--svg needs a directory", "DIR");
  cl.text("--json", &json_file, "the results as JSON", "--json needs a file", "FILE");
  cl.text("--export-milp", &opt.export_dir, "every MILP solved, in MPS (stepN_METHOD_robotID.mps, stepN_cgo_groupG.mps)",
          "--export-milp needs a directory", "DIR");
  cl.text("--record", &opt.record_file,
          "(one ETA method) every planner input and output as a C++ include, for the replay benchmark on the emulated "
          "Cortex-M4 (benchmarks/mcu)",
          "--record needs a file", "FILE");
  cl.flag("--quiet", &quiet, "no progress lines on stderr");
  cl.value("--time-limit", "stop after the step under way once S seconds (wall clock) have passed",
           "--time-limit needs a number of seconds > 0", [&time_limit](const std::string& v) {
             char* end = nullptr;
             time_limit = std::strtod(v.c_str(), &end);
             if (end == v.c_str() || *end != '\0' || !(time_limit > 0) || time_limit > 1e9) {
               return std::string("--time-limit needs a number of seconds > 0");
             }
             return std::string();
           }, "S");
  cl.flag("--trap-on-assert", &trap,
          "keep eta's default assert handler (a failed check traps, as on a robot) instead of reporting it and stopping "
          "the run");
  cl.integer("--inject-assert", &opt.inject_assert_step, 1, 100000,
             "(tests of the stop path) report an eta assert at the start of step STEP", "a step");
  cl.footer(
      "A run that stops early (an eta assert: the step it fired in is dropped; SIGINT, SIGTERM or --time-limit: after "
      "the step under way) prints the tables and writes the JSON of the steps it finished, marked partial, and exits "
      "with status 4. Invariant violations: status 3; bad arguments: 2.");
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  const auto usage_error = [&cl](const std::string& what) { return cl.error(what); };
  auth = auth || key_given;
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
