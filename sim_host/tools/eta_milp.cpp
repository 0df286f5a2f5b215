// eta_milp: solve an MPS file with eta's solver (large host capacity, double; --float: float).
//   eta_milp FILE.mps [--node-limit N] [--dive-period N] [--improve] [--probing N] [--propagate] [--pump N] [--reliability N]
//            [--strong-candidates N] [--strong-lookahead N] [--strong-pivots N] [--float]
//            [--write-mps OUT] [--write-lp OUT] [--solution OUT]
// prints: status <name> objective <value> bound <value> nodes <n> pivots <n> time_us <t>
//         factorizations <n> forced <n> factor_peak <entries> dives <n> dive_lps <n> dive_incumbents <n>
//         improvement_lps <n> improvements <n> cuts <n> probing_fixed <n> propagation_pruned <n> pump_lps <n>
//         pump_incumbents <n> strong_lps <n> strong_closed <n>
// Exit codes: 0 solved (any solver status), 2 bad usage or malformed file.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "eta/sim/host_capacity.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/run_guard.hpp"
#include "cli.hpp"

namespace {
eta::sim::HostProblem g_problem;
eta::sim::HostWorkspace g_workspace;
eta::milp::Problem<float, eta::sim::kHostRows, eta::sim::kHostCols, eta::sim::kHostNnz> g_problem_f;
eta::milp::Workspace<float, eta::sim::kHostRows, eta::sim::kHostCols, eta::sim::kHostNnz, eta::sim::kHostNodes>
    g_workspace_f;

/// An unsigned count into *out (zero_ok: 0 allowed), at most max.
bool parse_count(const std::string& s, std::uint32_t* out, bool zero_ok = false, std::uint32_t max = 0xFFFFFFFFu) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || *end != '\0' || (v == 0 && !zero_ok) || v > max) return false;
  *out = static_cast<std::uint32_t>(v);
  return true;
}

/// Writes r's incumbent as "name value" lines (the columns of m, in order). @return false on a write error.
template <typename T>
bool write_solution(const eta::milp::Result<T>& r, const eta::sim::HostMilp& m, const std::string& path) {
  std::ofstream os(path);
  os.precision(17);
  if (r.has_incumbent()) {
    for (std::size_t j = 0; j < m.cols.size(); ++j) os << m.cols[j].name << " " << static_cast<double>(r.x[j]) << "\n";
  }
  return static_cast<bool>(os);
}

template <typename T>
void report(const eta::milp::Result<T>& r, long long us) {
  std::printf("status %s objective %.10g bound %.10g nodes %u pivots %u time_us %lld factorizations %u forced %u "
              "factor_peak %u dives %u dive_lps %u dive_incumbents %u improvement_lps %u improvements %u "
              "cuts %u probing_fixed %u propagation_pruned %u pump_lps %u pump_incumbents %u strong_lps %u strong_closed %u\n",
              eta::milp::to_string(r.status), static_cast<double>(r.objective), static_cast<double>(r.best_bound),
              r.nodes, r.iterations, us, r.refactorizations, r.forced_refactorizations, r.factor_nnz_max, r.dives,
              r.dive_lps, r.dive_incumbents, r.improvement_lps, r.improvements, r.cuts, r.probing_fixed, r.propagation_pruned, r.pump_lps, r.pump_incumbents, r.strong_lps, r.strong_closed);
}
/// Solves p, prints the result line and writes the solution file. @return the exit code.
template <typename T>
int solve_and_report(const eta::milp::ProblemView<T>& p, const eta::milp::WorkspaceView<T>& ws,
                     const eta::milp::Settings<T>& settings, const eta::sim::HostMilp& model, const std::string& out_solution) {
  const auto t0 = std::chrono::steady_clock::now();
  const eta::milp::Result<T> r = eta::milp::solve(p, ws, settings);
  const auto t1 = std::chrono::steady_clock::now();
  report(r, static_cast<long long>(std::chrono::duration_cast<std::chrono::microseconds>(t1 - t0).count()));
  if (!out_solution.empty() && !write_solution(r, model, out_solution)) {
    std::cerr << "eta_milp: cannot write " << out_solution << "\n";
    return 2;
  }
  return eta::sim::assert_count() == 0 ? 0 : eta::sim::kExitStopped;  // an eta assert was reported above
}
}  // namespace

int main(int argc, char** argv) {
  eta::sim::install_run_guard("eta_milp", false);  // one solve: a signal ends it
  std::string file, out_mps, out_lp, out_solution;
  eta::milp::Settings<double> settings;
  settings.extensions = eta::milp::extended_search<double>();  // a host tool: every stage
  bool use_float = false;
  eta::sim::cli::CommandLine cl("eta_milp", "eta_milp: solves an MPS file with eta's solver (host capacity, double; --float: float)");
  cl.positional("file", &file, "the MILP in MPS format");
  const auto count = [&cl](const std::string& name, std::uint32_t* out, bool zero_ok, const std::string& needs,
                           const std::string& help) {
    cl.value(name, help, needs, [=](const std::string& v) {
      return parse_count(v, out, zero_ok) ? std::string() : needs;
    }, "N");
  };
  count("--node-limit", &settings.max_nodes, false, "--node-limit needs a positive count", "branch-and-bound nodes (default: 100000)");
  count("--dive-period", &settings.dive_period, false, "--dive-period needs a positive count", "a dive at the root, then every N nodes");
  cl.flag("--improve", &settings.improve_incumbent, "incumbent improvement after each new incumbent");
  count("--probing", &settings.probing_rounds, true, "--probing needs a count of rounds", "rounds of root probing");
  cl.flag("--propagate", &settings.node_propagation, "bound propagation before each node LP");
  count("--pump", &settings.pump_rounds, true, "--pump needs a count of rounds", "feasibility-pump rounds at the root");
  std::uint32_t reliability = settings.reliability, candidates = settings.strong_candidates,
                lookahead = settings.strong_lookahead, strong_pivots = settings.strong_pivots;
  const auto small = [&cl](const std::string& name, std::uint32_t* out, std::uint32_t max, const std::string& help) {
    const std::string needs = name + " needs a count up to " + std::to_string(max);
    cl.value(name, help, needs, [=](const std::string& v) {
      return parse_count(v, out, true, max) ? std::string() : needs;
    }, "N");
  };
  small("--reliability", &reliability, 0xFFu, "reliability branching: strong branching until N observations (0: off)");
  small("--strong-candidates", &candidates, 16u, "columns strong branching scores per node (default: 8)");
  small("--strong-lookahead", &lookahead, 0xFFu, "candidates in a row that do not beat the best before it stops (default: 4)");
  small("--strong-pivots", &strong_pivots, 0xFFFFu, "pivots per trial LP (0: twice a node LP's mean)");
  cl.flag("--float", &use_float, "solve in float (the MCU scalar)");
  cl.text("--write-mps", &out_mps, "the problem as read, in MPS", "--write-mps needs a file", "OUT");
  cl.text("--write-lp", &out_lp, "the problem as read, in LP format", "--write-lp needs a file", "OUT");
  cl.text("--solution", &out_solution, "the incumbent, one 'column value' line per column (nothing without one)",
          "--solution needs a file", "OUT");
  cl.footer("Prints: status NAME objective V bound V nodes N pivots N time_us T and the stages' counters. "
            "Exit codes: 0 solved (any solver status), 2 bad usage or malformed file.");
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  if (file.empty()) return cl.error("no input file");
  settings.reliability = static_cast<std::uint8_t>(reliability);
  settings.strong_candidates = static_cast<std::uint8_t>(candidates);
  settings.strong_lookahead = static_cast<std::uint8_t>(lookahead);
  settings.strong_pivots = static_cast<std::uint16_t>(strong_pivots);
  eta::sim::HostMilp model;
  const std::string err = eta::sim::read_mps_file(file, model);
  if (!err.empty()) {
    std::cerr << "eta_milp: " << err << "\n";
    return 2;
  }
  auto p = g_problem.view();
  const eta::Status st = eta::sim::load(model, p);
  if (st != eta::Status::Ok) {
    std::cerr << "eta_milp: " << file << ": does not fit the host capacity (" << eta::to_string(st) << ")\n";
    return 2;
  }
  if (!out_mps.empty()) {
    std::ofstream os(out_mps);
    eta::sim::write_mps(static_cast<const eta::milp::ProblemView<double>&>(p), os, &model);
    if (!os) return cl.error("cannot write " + out_mps);
  }
  if (!out_lp.empty()) {
    std::ofstream os(out_lp);
    eta::sim::write_lp(static_cast<const eta::milp::ProblemView<double>&>(p), os, &model);
    if (!os) return cl.error("cannot write " + out_lp);
  }
  if (use_float) {
    auto pf = g_problem_f.view();
    if (eta::sim::load(model, pf) != eta::Status::Ok) {
      std::cerr << "eta_milp: " << file << ": does not fit the host capacity in float\n";
      return 2;
    }
    return solve_and_report(pf, g_workspace_f.view(), eta::milp::same_search<float>(settings), model, out_solution);
  }
  return solve_and_report(static_cast<const eta::milp::ProblemView<double>&>(p), g_workspace.view(), settings, model,
                          out_solution);
}
