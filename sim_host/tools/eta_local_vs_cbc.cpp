// eta_local_vs_cbc: the planner's answers to its own local MILPs against CBC's optimum, in one
// process. Runs a scenario with ETA w/Int.Dir.Tgt (Planner<DefaultConfig> capacity, float),
// exports the local MILP of every plan() solve, reads each back, and solves it with CBC (in
// process, preprocessing off) and with eta's generic solver (double, no planner heuristic, node
// propagation and propagating dives every 10 nodes, CBC's time as its time limit).
//   eta_local_vs_cbc [--scenario S] [--steps N] [--cbc-seconds S] [--min-optimal-percent P]
//                    [--generic-node-limit N] [--compare-* ...] [--no-cbc]
// --compare-*: a paired comparison of two planner tunings on the same local MILPs: every plan()
// solve is also solved with the run's tuning changed as these say (SimOptions::compare_tuning),
// and the summary counts where that variant's answer is better, worse or the same, its pivots
// and scorings, and (with CBC) its CBC optima. --no-cbc: only that comparison.
// --generic-node-limit: the generic solver has no time limit but this node limit (a verdict
// independent of the machine's load), and must prove CBC's optimum on every MILP CBC proved.
// Prints one line per MILP and a summary. Exit codes: 0 the planner has CBC's T (targets
// covered) on every MILP CBC solved and CBC's optimum on at least P percent of those CBC proved
// (and, with --generic-node-limit, the generic solver proved each of those); 1 otherwise; 2 bad
// usage, a failed run, or CBC missing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "eta/sim/cbc_bridge.hpp"
#include "eta/sim/host_capacity.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/run_guard.hpp"
#include "eta/sim/simulator.hpp"
#include "tool_support.hpp"

namespace {
eta::sim::HostProblem g_problem;
eta::sim::HostWorkspace g_workspace;

std::uint64_t clock_us(void*) {
  using namespace std::chrono;
  return static_cast<std::uint64_t>(duration_cast<microseconds>(steady_clock::now().time_since_epoch()).count());
}

/// A number in (lo, hi] (lo_open) or [lo, hi] into *out. @return it parsed.
bool to_double(const std::string& v, double lo, double hi, bool lo_open, double* out) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(lo_open ? d > lo : d >= lo) || !(d <= hi)) return false;
  *out = d;
  return true;
}
/// What the comparisons found so far.
struct Tally {
  std::size_t exported = 0;
  int crashed = 0, solved = 0, proven = 0, same_t = 0, optimal = 0, generic_proven = 0, generic_same = 0;
  int missed_c = 0, missed_a = 0, missed_e = 0;  ///< proven misses by the first term below CBC's after T
  double cbc_total = 0, generic_total = 0;
  std::vector<double> losses;  ///< relative loss of the planner's objective on each MILP CBC proved
  int variant_optimal = 0;     ///< --compare-*: the variant has CBC's proven optimum
};

/// --compare-*: the tuning changes, and the variant against the run on the plan() solves.
struct Variant {
  int restarts = -1, restart_calls = -1, evaluations = -1, nodes = -1, improve = -1, heuristic_period = -1, stall = -1;  ///< -1: the run's
  bool any() const {
    return restarts >= 0 || restart_calls >= 0 || evaluations >= 0 || nodes >= 0 || improve >= 0 || heuristic_period >= 0 || stall >= 0;
  }
  void apply(eta::planner::PlannerTuning& t) const {
    if (restarts >= 0) t.search_restarts = static_cast<std::uint8_t>(restarts);
    if (restart_calls >= 0) t.search_restart_calls = static_cast<std::uint8_t>(restart_calls);
    if (evaluations >= 0) t.search_evaluations = static_cast<std::uint32_t>(evaluations);
    if (nodes >= 0) t.solver.max_nodes = static_cast<std::uint32_t>(nodes);
    if (improve >= 0) t.solver.improve_incumbent = improve != 0;
    if (heuristic_period >= 0) t.solver.heuristic_period = static_cast<std::uint32_t>(heuristic_period);
    if (stall >= 0) t.search_stall = static_cast<std::uint32_t>(stall);
  }
  int paired = 0, better = 0, worse = 0, same = 0, unsolved = 0;
  std::uint64_t pivots = 0, variant_pivots = 0, scorings = 0, variant_scorings = 0, nodes_run = 0, variant_nodes = 0;
};

/// Objective b equals reference a: within 1e-6 of |a| (at least 1). Every comparison here uses it.
bool same_objective(double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(a)); }

/// One plan() solve into the variant's tally.
void pair_one(const eta::sim::GroupSolve& g, Variant& v) {
  const bool run_has = eta::milp::has_solution(g.status), variant_has = g.compare.solved && eta::milp::has_solution(g.compare.status);
  if (!run_has || !variant_has) {
    ++v.unsolved;
    return;
  }
  ++v.paired;
  if (same_objective(g.objective, g.compare.objective)) {
    ++v.same;
  } else if (g.compare.objective > g.objective) {
    ++v.better;
  } else {
    ++v.worse;
  }
  v.pivots += g.pivots;
  v.variant_pivots += g.compare.pivots;
  v.scorings += g.period_scorings;
  v.variant_scorings += g.compare.scorings;
  v.nodes_run += g.nodes;
  v.variant_nodes += g.compare.nodes;
}

/// The generic configuration (eta_milp --propagate --dive-period 10): a node limit, else CBC's
/// time on this MILP as its time limit.
eta::milp::Settings<double> generic_settings(long generic_nodes, double cbc_seconds) {
  eta::milp::Settings<double> s;
  s.extensions = eta::milp::extended_search<double>();
  s.node_propagation = true;
  s.dive_period = 10;
  if (generic_nodes > 0) {
    s.max_nodes = static_cast<std::uint32_t>(generic_nodes);
    s.max_iterations = 0xFFFFFFFFu;
  } else {
    s.clock = &clock_us;
    s.time_limit_us = static_cast<std::uint64_t>(std::max(cbc_seconds, 1e-3) * 1e6);
  }
  return s;
}

/// The exported MILP of solve g against CBC and the generic solver: one line, and the tally.
/// @return empty, else the error.
std::string compare_one(const eta::sim::GroupSolve& g, const std::filesystem::path& dir, double cbc_seconds, long generic_nodes,
                        Tally& t) {
  ++t.exported;
  const std::string name = "step" + std::to_string(g.step) + "_intdirtgt_robot" + std::to_string(g.group) + ".mps";
  eta::sim::HostMilp model;
  const std::string e = eta::sim::read_mps_file((dir / name).string(), model);
  auto p = g_problem.view();
  if (!e.empty() || eta::sim::load(model, p) != eta::Status::Ok) {
    return name + ": " + (e.empty() ? "does not fit the host capacity" : e);
  }
  const eta::sim::CbcOutcome c = eta::sim::solve_with_cbc(p, cbc_seconds);
  const eta::milp::Settings<double> s = generic_settings(generic_nodes, c.seconds);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = eta::milp::solve(p, g_workspace.view(), s);
  const double generic_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.crashed += c.crashed ? 1 : 0;
  const bool have_cbc = c.ran && !c.crashed && !c.infeasible && std::isfinite(c.objective);
  const double alpha = static_cast<double>(std::max<std::int64_t>(g.alpha, 1));
  const long eta_t = static_cast<long>(std::floor(g.objective / alpha + 1e-9));
  const long cbc_t = have_cbc ? static_cast<long>(std::floor(c.objective / alpha + 1e-9)) : -1;
  // The lexicographic weights (model::lexicographic_weights): alpha = gamma (pairs + 1)^2 and
  // beta = gamma (pairs + 1), so each objective splits into its C, A and E parts.
  const auto pairs = static_cast<std::int64_t>(g.robots) * (g.robots - 1) / 2;
  const double gamma = std::max(1.0, alpha / static_cast<double>((pairs + 1) * (pairs + 1)));
  const double beta = gamma * static_cast<double>(pairs + 1);
  const auto split = [&](double obj, long tt, long* c_part, long* a_part, long* e_part) {
    const double rest = obj - static_cast<double>(tt) * alpha;
    const double c_count = std::floor(rest / beta + 1e-9);
    *c_part = static_cast<long>(c_count);
    const double after_c = rest - c_count * beta;
    const double a = std::floor(after_c / gamma + 1e-9);
    *a_part = static_cast<long>(a);
    *e_part = std::lround(after_c - a * gamma);
  };
  long eta_c = 0, eta_a = 0, eta_e = 0, cbc_c = -1, cbc_a = -1, cbc_e = -1;
  split(g.objective, eta_t, &eta_c, &eta_a, &eta_e);
  if (have_cbc) split(c.objective, cbc_t, &cbc_c, &cbc_a, &cbc_e);
  double loss = 0;
  if (have_cbc) {
    ++t.solved;
    // CBC stopped by its time limit: its incumbent's T is a lower bound on the optimum's.
    t.same_t += (c.optimal ? eta_t == cbc_t : eta_t >= cbc_t) ? 1 : 0;
    if (c.optimal) {
      ++t.proven;
      const double scale = std::max(1.0, std::fabs(c.objective));
      loss = (c.objective - g.objective) / scale;
      t.losses.push_back(loss);
      const bool same = same_objective(c.objective, g.objective);
      t.optimal += same ? 1 : 0;
      if (g.compare.solved && eta::milp::has_solution(g.compare.status) && same_objective(c.objective, g.compare.objective)) {
        ++t.variant_optimal;
      }
      if (!same && eta_t == cbc_t) {
        if (eta_c < cbc_c) {
          ++t.missed_c;
        } else if (eta_a < cbc_a) {
          ++t.missed_a;
        } else {
          ++t.missed_e;
        }
      }
      if (r.status == eta::milp::MilpStatus::Optimal && same_objective(c.objective, r.objective)) ++t.generic_same;
      if (r.status == eta::milp::MilpStatus::Optimal) {
        ++t.generic_proven;
        t.generic_total += generic_s;
        t.cbc_total += c.seconds;
      }
    }
  }
  const char* cbc_status = c.crashed ? "crashed" : c.optimal ? "optimal" : c.infeasible ? "infeasible" : "stopped";
  std::printf("%s %.1f %.1f %s %.2f %ld %ld %ld %ld %ld %ld %ld %ld %.5f %s %.2f", name.c_str(), g.objective,
              c.objective, cbc_status, c.seconds, eta_t, cbc_t, eta_c, cbc_c, eta_a, cbc_a, eta_e, cbc_e, loss,
              eta::milp::to_string(r.status), generic_s);
  if (g.compare.solved) std::printf(" %.1f", g.compare.objective);
  std::printf("\n");
  return "";
}

/// The paired comparison's lines (--compare-*).
void summarize_variant(const Variant& v, const Tally& t, bool cbc) {
  const auto ratio = [](std::uint64_t a, std::uint64_t b) { return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  std::printf("variant against the run on %d plan() solves (%d without an answer from either): better %d, worse %d, same %d\n",
              v.paired, v.unsolved, v.better, v.worse, v.same);
  std::printf("variant work on those: pivots %llu against %llu (x%.3f), scorings %llu against %llu (x%.3f), nodes %llu against %llu\n",
              static_cast<unsigned long long>(v.variant_pivots), static_cast<unsigned long long>(v.pivots), ratio(v.variant_pivots, v.pivots),
              static_cast<unsigned long long>(v.variant_scorings), static_cast<unsigned long long>(v.scorings),
              ratio(v.variant_scorings, v.scorings), static_cast<unsigned long long>(v.variant_nodes),
              static_cast<unsigned long long>(v.nodes_run));
  if (cbc) std::printf("variant has CBC's optimum: %d of %d proven (the run: %d)\n", t.variant_optimal, t.proven, t.optimal);
}

/// Prints the summary. @return the verdict (see the exit codes above).
bool summarize(Tally& t, double cbc_seconds, double min_percent, long generic_nodes) {
  std::sort(t.losses.begin(), t.losses.end());
  const double pct = t.proven > 0 ? 100.0 * t.optimal / t.proven : 0.0;
  std::printf("local MILPs %zu, CBC solved %d (proven optimal %d within %.0f s), CBC crashed on %d\n", t.exported, t.solved,
              t.proven, cbc_seconds, t.crashed);
  std::printf("planner has CBC's T: %d of %d\n", t.same_t, t.solved);
  std::printf("planner has CBC's optimum: %d of %d proven (%.1f%%), loss median %.5f worst %.5f\n", t.optimal, t.proven, pct,
              t.losses.empty() ? 0.0 : t.losses[t.losses.size() / 2], t.losses.empty() ? 0.0 : t.losses.back());
  std::printf("misses with CBC's T, by the first term below CBC's: C %d, A %d, E %d\n", t.missed_c, t.missed_a,
              t.missed_e);
  if (generic_nodes > 0) {
    std::printf("generic eta solver proves %d of %d within %ld nodes, %d at CBC's optimum (eta %.2f s, CBC %.2f s on those)\n",
                t.generic_proven, t.proven, generic_nodes, t.generic_same, t.generic_total, t.cbc_total);
  } else {
    std::printf("generic eta solver proves %d of %d within CBC's time on each (eta %.2f s, CBC %.2f s on those)\n",
                t.generic_proven, t.proven, t.generic_total, t.cbc_total);
  }
  return t.same_t == t.solved && t.solved > 0 && pct >= min_percent && (generic_nodes == 0 || t.generic_same == t.proven);
}

}  // namespace

int main(int argc, char** argv) {
  eta::sim::install_run_guard("eta_local_vs_cbc", false);  // its solves run after the run: a signal ends it
  std::string scenario = "paper";
  int steps = 5;
  double cbc_seconds = 60;
  double min_percent = 0;
  long generic_nodes = 0;  // 0: CBC's time as the generic solver's limit
  eta::sim::SimOptions opt;  // the planner's run (its defaults unless an option says otherwise)
  eta::sim::cli::CommandLine cl("eta_local_vs_cbc",
                                "eta_local_vs_cbc: the planner's answers to its own local MILPs (ETA w/Int.Dir.Tgt) against "
                                "CBC's optimum");
  cl.text("--scenario", &scenario, "the scenario (as eta_sim's; default: paper)", "--scenario needs a value", "SCENARIO");
  cl.integer("--steps", &steps, 1, 100000, "planning periods (default: 5)");
  cl.value("--cbc-seconds", "CBC's time limit per MILP [s] (default: 60)", "--cbc-seconds needs a positive number",
           [&cbc_seconds](const std::string& v) {
             return to_double(v, 0, 1e9, true, &cbc_seconds) ? std::string() : "--cbc-seconds needs a positive number";
           }, "S");
  cl.value("--min-optimal-percent", "pass only when the planner has CBC's optimum on at least P% of those CBC proved",
           "--min-optimal-percent needs 0..100", [&min_percent](const std::string& v) {
             return to_double(v, 0, 100, false, &min_percent) ? std::string() : "--min-optimal-percent needs 0..100";
           }, "P");
  cl.integer("--generic-node-limit", &generic_nodes, 1, 100000000,
             "the generic solver without a time limit but this node limit; it must prove CBC's optimum on every MILP CBC "
             "proved");
  cl.integer("--eta-nodes", &opt.eta_nodes, 1, 10000000,
             "node limit of each local MILP (default: " + eta::sim::tools::preset_nodes() + ")");
  eta::sim::tools::add_local_milp_options(cl, opt);
  Variant variant;
  cl.integer("--compare-restarts", &variant.restarts, 0, long{eta::planner::kMaxSearchRestarts},
             "paired comparison: the variant's PlannerTuning::search_restarts");
  cl.integer("--compare-restart-calls", &variant.restart_calls, 0, 255,
             "paired comparison: the variant's PlannerTuning::search_restart_calls (255: every call)");
  cl.integer("--compare-evaluations", &variant.evaluations, 0, 100000000,
             "paired comparison: the variant's PlannerTuning::search_evaluations");
  cl.integer("--compare-nodes", &variant.nodes, 1, 10000000, "paired comparison: the variant's node limit");
  cl.integer("--compare-heuristic-period", &variant.heuristic_period, 1, 10000000,
             "paired comparison: the variant's tuning.solver.heuristic_period (the position search at the root and "
             "every N-th node)");
  cl.integer("--compare-stall", &variant.stall, 0, 100000000,
             "paired comparison: the variant's PlannerTuning::search_stall (a restart's descent ends after this many "
             "scorings without a kept move; 0: never)");
  cl.integer("--compare-improve", &variant.improve, 0, 1,
             "paired comparison: the variant's tuning.solver.improve_incumbent (0 or 1)");
  bool no_cbc = false;
  cl.flag("--no-cbc", &no_cbc, "only the paired comparison (needs a --compare-* option): no MILP export, no CBC");
  cl.footer("Exit codes: 0 the planner has CBC's T on every MILP CBC solved and CBC's optimum on at least P percent of "
            "those CBC proved (and the generic solver proved each of those under --generic-node-limit); 1 otherwise; 2 "
            "bad usage, a failed run, or CBC missing.");
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  if (no_cbc && !variant.any()) return cl.error("--no-cbc needs a --compare-* option");
  if (variant.any()) opt.compare_tuning = [&variant](eta::planner::PlannerTuning& t) { variant.apply(t); };
  if (!no_cbc && !eta::sim::cbc_available()) {
    std::cerr << "eta_local_vs_cbc: built without CBC (coinor-libcbc-dev)\n";
    return 2;
  }
  eta::sim::Scenario sc;
  const std::string err = eta::sim::load_scenario_arg(scenario, sc);
  if (!err.empty()) return cl.error(err);
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("eta_local_vs_cbc_" + std::to_string(::getpid()));
  opt.steps = steps;
  if (!no_cbc) {
    fs::create_directories(dir);
    opt.export_dir = dir.string();
  }
  eta::sim::MethodResult res;
  const std::string run = eta::sim::run_method(sc, eta::sim::Method::IntDirTgt, opt, res);
  if (!run.empty()) {
    fs::remove_all(dir);
    std::cerr << "eta_local_vs_cbc: " << run << "\n";
    return 2;
  }
  if (res.partial) {
    fs::remove_all(dir);
    std::cerr << "eta_local_vs_cbc: the run stopped early (" << res.stop_reason << ")\n";
    return eta::sim::kExitStopped;
  }
  Tally tally;
  for (const auto& g : res.solves) {
    if (g.round == 0) pair_one(g, variant);
  }
  if (no_cbc) {
    summarize_variant(variant, tally, false);
    return 0;
  }
  std::printf("file eta_objective cbc_objective cbc_status cbc_s eta_T cbc_T eta_C cbc_C eta_A cbc_A eta_E cbc_E loss "
              "generic_status generic_s%s\n", variant.any() ? " variant_objective" : "");
  for (const auto& g : res.solves) {
    if (g.round != 0) continue;  // update()'s re-solves are not exported
    const std::string e = compare_one(g, dir, cbc_seconds, generic_nodes, tally);
    if (!e.empty()) {
      std::cerr << "eta_local_vs_cbc: " << e << "\n";
      fs::remove_all(dir);
      return 2;
    }
  }
  fs::remove_all(dir);
  const bool verdict = summarize(tally, cbc_seconds, min_percent, generic_nodes);
  if (variant.any()) summarize_variant(variant, tally, true);
  return verdict ? 0 : 1;
}
