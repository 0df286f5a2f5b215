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

/// What eta_sim's command line says.
struct SimArgs {
  std::string scenario = "paper", method = "all", svg_dir, json_file;
  std::string loss_spec;  ///< the --loss models joined by '+' (the report's name for them)
  eta::sim::SimOptions opt;
  bool quiet = false, auth = false, key_given = false, trap = false;
  double time_limit = 0;  ///< [s], 0: none
};

/// Every option of eta_sim on cl, in --help order (a table: one declaration per option).
void declare_options(eta::sim::cli::CommandLine& cl, SimArgs& a) {
  cl.text("--scenario", &a.scenario,
          "paper (the default, built in), FILE (the format of sim_host/scenarios/paper.scn), generated:ROBOTS[:SEED] or "
          "random:SEED[:robots=N,width=W,height=H,obstacles=K,targets=M,layout=clustered|spread,required=R,explored=N,churn=1]",
          "--scenario needs a value", "SCENARIO");
  cl.text("--method", &a.method, "cgo|int|dir|intdir|intdirtgt|all, or a comma-separated list (default: all)",
          "--method needs a value", "M");
  cl.integer("--steps", &a.opt.steps, 1, 100000, "planning periods (default: " + std::to_string(a.opt.steps) + ")");
  cl.value("--seed", "seed of the link models (default: 1)", "--seed needs a non-negative integer", [&a](const std::string& v) {
    long n = 0;
    if (!to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return std::string("--seed needs a non-negative integer");
    a.opt.seed = static_cast<std::uint64_t>(n);
    return std::string();
  }, "S");
  cl.integer("--rounds", &a.opt.rounds, 1, 255, "exchange rounds per period (default: " + std::to_string(a.opt.rounds) + ")");
  cl.repeated("--loss", "bernoulli:P | burst:PGB,PBG[,LB] | distance:P | partition:A-B | delay:P | dup:P | corrupt:P; the "
              "models combine",
              "--loss needs a model", [&](const std::string& v) {
                const std::string e = eta::sim::parse_loss(v, a.opt.loss);
                if (e.empty()) a.loss_spec += (a.loss_spec.empty() ? "" : "+") + v;
                return e;
              }, "MODEL");
  cl.repeated("--fault", "crash:ID@STEP | restart:ID@STEP | silent:ID@STEP | skew:ID (ETA)",
              "--fault needs KIND:ID@STEP or skew:ID", [&a](const std::string& v) {
                eta::sim::Fault f;
                const std::string e = eta::sim::parse_fault(v, f);
                if (e.empty()) a.opt.faults.push_back(f);
                return e;
              }, "F");
  cl.flag("--auth", &a.auth, "authenticate every frame (SipHash-2-4 tag; ETA), a team key derived from the seed");
  cl.value("--auth-key", "the same with this key (32 hex digits)", "--auth-key needs 32 hex digits (128 bits)",
           [&](const std::string& v) {
             const std::string e = eta::sim::parse_auth_key(v, a.opt.key);
             if (e.empty()) a.key_given = true;
             return e;
           }, "HEX");
  cl.value("--attack", "forge:P | replay:P | spoof:ID: an attacker in range of every robot (ETA); the tables and JSON count "
           "its frames injected and accepted",
           "--attack needs forge:P, replay:P or spoof:ID",
           [&a](const std::string& v) { return eta::sim::parse_attack(v, a.opt.attack); }, "A");
  cl.integer("--eta-nodes", &a.opt.eta_nodes, 1, 10000000,
             "node limit of each ETA local MILP (default: " + eta::sim::tools::preset_nodes() + ")");
  cl.integer("--cgo-nodes", &a.opt.cgo_nodes, 1, 10000000,
             "node limit of each CGO MILP (default: " + std::to_string(a.opt.cgo_nodes) + ")");
  eta::sim::tools::add_local_milp_options(cl, a.opt);
  cl.flag("--cgo-reference", &a.opt.cgo_reference,
          "ETA methods: also solve CGO on every period's world and record the team objective of its plan (JSON "
          "cgo_objective), the reference for the rounds");
  cl.integer("--cgo-rows", &a.opt.cgo_rows, 1, 65535,
             "rows of MILP memory CGO may use (default: all, enough for any group of ETA_MAX_ROBOTS robots); a group "
             "that does not fit is a warning, its robots stay");
  cl.text("--svg", &a.svg_dir, "one SVG per step and method, and DIR/index.html", "--svg needs a directory", "DIR");
  cl.text("--json", &a.json_file, "the results as JSON", "--json needs a file", "FILE");
  cl.text("--export-milp", &a.opt.export_dir, "every MILP solved, in MPS (stepN_METHOD_robotID.mps, stepN_cgo_groupG.mps)",
          "--export-milp needs a directory", "DIR");
  cl.text("--record", &a.opt.record_file,
          "(one ETA method) every planner input and output as a C++ include, for the replay benchmark on the emulated "
          "Cortex-M4 (benchmarks/mcu)",
          "--record needs a file", "FILE");
  cl.flag("--quiet", &a.quiet, "no progress lines on stderr");
  cl.value("--time-limit", "stop after the step under way once S seconds (wall clock) have passed",
           "--time-limit needs a number of seconds > 0", [&a](const std::string& v) {
             char* end = nullptr;
             a.time_limit = std::strtod(v.c_str(), &end);
             if (end == v.c_str() || *end != '\0' || !(a.time_limit > 0) || a.time_limit > 1e9) {
               return std::string("--time-limit needs a number of seconds > 0");
             }
             return std::string();
           }, "S");
  cl.flag("--trap-on-assert", &a.trap,
          "keep eta's default assert handler (a failed check traps, as on a robot) instead of reporting it and stopping "
          "the run");
  cl.integer("--inject-assert", &a.opt.inject_assert_step, 1, 100000,
             "(tests of the stop path) report an eta assert at the start of step STEP", "a step");
  cl.footer(
      "A run that stops early (an eta assert: the step it fired in is dropped; SIGINT, SIGTERM or --time-limit: after "
      "the step under way) prints the tables and writes the JSON of the steps it finished, marked partial, and exits "
      "with status 4. Invariant violations: status 3; bad arguments: 2.");
}

/// The methods of --method: all, one, or a comma-separated list. @return empty, else the error.
std::string parse_methods(const std::string& arg, std::vector<eta::sim::Method>& methods) {
  if (arg == "all") {
    methods = {eta::sim::Method::Int, eta::sim::Method::Dir, eta::sim::Method::IntDir, eta::sim::Method::IntDirTgt,
               eta::sim::Method::Cgo};
    return "";
  }
  std::string rest = arg;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string one = rest.substr(0, comma);
    eta::sim::Method m;
    if (!eta::sim::parse_method(one, m)) return "unknown method '" + one + "'";
    methods.push_back(m);
    if (comma == std::string::npos) return "";
    rest = rest.substr(comma + 1);
  }
}

/// Runs the methods in turn (a stopped one ends the run), prints the tables, writes the JSON
/// and SVGs. @return the exit code.
int run(const eta::sim::Scenario& sc, const std::vector<eta::sim::Method>& methods, const SimArgs& a) {
  const eta::sim::SimOptions& opt = a.opt;
  eta::sim::RunReport report;
  report.scenario = &sc;
  report.options = opt;
  report.loss_spec = a.loss_spec.empty() ? "none" : a.loss_spec;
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
  if (!a.json_file.empty()) {
    std::ofstream f(a.json_file);
    if (!f) {
      std::cerr << "eta_sim: cannot write " << a.json_file << "\n";
      return 1;
    }
    eta::sim::write_json(report, f);
  }
  if (!a.svg_dir.empty()) {
    const std::string e = eta::sim::write_svgs(report, a.svg_dir);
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

}  // namespace

int main(int argc, char** argv) {
  eta::sim::install_run_guard("eta_sim");
  SimArgs a;
  eta::sim::cli::CommandLine cl("eta_sim", "eta_sim: runs the ETA methods and CGO on a scenario and prints the paper's tables");
  declare_options(cl, a);
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  a.auth = a.auth || a.key_given;
  if (a.trap) (void)eta::set_assert_handler(nullptr);
  eta::sim::set_time_limit(a.time_limit);
  a.opt.authenticate = a.auth;
  if (a.auth && !a.key_given) a.opt.key = eta::sim::simulation_key(a.opt.seed);
  std::vector<eta::sim::Method> methods;
  const std::string me = parse_methods(a.method, methods);
  if (!me.empty()) return cl.error(me);
  if (!a.opt.record_file.empty() && (methods.size() != 1 || methods[0] == eta::sim::Method::Cgo)) {
    return cl.error("--record needs one ETA method (int, dir, intdir or intdirtgt)");
  }
  eta::sim::Scenario sc;
  const std::string err = eta::sim::load_scenario_arg(a.scenario, sc);
  if (!err.empty()) {
    std::cerr << "eta_sim: scenario " << err << "\n";
    return 2;
  }
  for (const std::string* d : {&a.svg_dir, &a.opt.export_dir}) {
    if (!d->empty() && !make_dir(*d)) {
      std::cerr << "eta_sim: cannot create directory " << *d << "\n";
      return 2;
    }
  }
  if (!a.quiet) a.opt.progress = [](const std::string& line) { std::cerr << "[eta_sim] " << line << "\n"; };
  return run(sc, methods, a);
}
