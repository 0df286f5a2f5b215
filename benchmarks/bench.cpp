// eta_bench: the numbers users choose eta on (see --help). A report, never a pass/fail.
//   paper:   ETA (target assignment) per-robot planning time and CGO time on the paper's scenario,
//            measured in the same run, and their ratio;
//   cbc:     the same local and CGO MILPs (exported by the run, read back) solved by eta's solver
//            and by CBC in this process: time ratio and objective agreement;
//   m4:      with --m4-build DIR, the cross-built planner replay under QEMU (instructions per
//            planning call), the production image's text/data/bss and the worst-case stack;
//   scaling: ETA per-robot time and messages for 8 ... 1024 robots at constant density, and CGO
//            while the team fits one CGO problem (ETA_MAX_ROBOTS robots).
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "eta/planner/planner.hpp"
#include "eta/sim/cbc_bridge.hpp"
#include "eta/sim/host_capacity.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/simulator.hpp"

namespace {

using namespace eta::sim;

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}
double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
std::string run_capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  pclose(p);
  return out;
}
std::string num_or_null(const std::optional<double>& v, int prec = 1) {
  if (!v) return "null";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(prec);
  o << *v;
  return o.str();
}

struct CbcRow {
  std::string name;
  int rows = 0, cols = 0;
  bool both_optimal = false, agree = false;
  double eta_s = 0, cbc_s = 0, eta_obj = 0, cbc_obj = 0;
};

// Large enough for the CGO MILPs of the paper scenario (about 1,000 rows); heap (host only).
using BenchProblem = eta::milp::Problem<double, 3072, 4096, 65535>;
using BenchWorkspace = eta::milp::Workspace<double, 3072, 4096, 65535, 1u << 16>;
std::unique_ptr<BenchProblem> g_problem;
std::unique_ptr<BenchWorkspace> g_workspace;

std::vector<CbcRow> cbc_side_by_side(const std::string& dir, const std::string& pattern, std::uint32_t node_limit,
                                     double cbc_seconds) {
  std::vector<CbcRow> rows;
  const std::string list = run_capture("ls " + dir + "/" + pattern + " 2>/dev/null");
  std::istringstream in(list);
  std::string f;
  while (std::getline(in, f)) {
    HostMilp m;
    if (!read_mps_file(f, m).empty()) continue;
    if (!g_problem) {
      g_problem = std::make_unique<BenchProblem>();
      g_workspace = std::make_unique<BenchWorkspace>();
    }
    auto p = g_problem->view();
    if (load(m, p) != eta::Status::Ok) continue;
    CbcRow r;
    r.name = f.substr(f.find_last_of('/') + 1);
    r.rows = p.rows();
    r.cols = p.cols();
    eta::milp::Settings<double> s;
    s.max_nodes = node_limit;
    const double t0 = now_s();
    const auto res = eta::milp::solve(p, g_workspace->view(), s);
    r.eta_s = now_s() - t0;
    r.eta_obj = res.objective;
    const CbcOutcome c = solve_with_cbc(p, cbc_seconds);
    r.cbc_s = c.seconds;
    r.cbc_obj = c.objective;
    r.both_optimal = c.ran && c.optimal && res.status == eta::milp::MilpStatus::Optimal;
    r.agree = r.both_optimal && std::fabs(r.eta_obj - r.cbc_obj) <= 1e-6 * std::max(1.0, std::fabs(r.cbc_obj));
    rows.push_back(r);
  }
  return rows;
}

void write_scaling_svg(const std::string& path, const std::vector<std::pair<int, double>>& eta,
                       const std::vector<std::pair<int, double>>& cgo) {
  std::ofstream f(path);
  const double w = 560, h = 360, l = 70, b = 50, t = 30, r = 20;
  double ymax = 1;
  for (const auto& [n, v] : eta) ymax = std::max(ymax, v);
  for (const auto& [n, v] : cgo) ymax = std::max(ymax, v);
  const double ly = std::log10(ymax) + 0.5;
  auto X = [&](int n) { return l + (std::log2(n) - 3) / 7.0 * (w - l - r); };
  auto Y = [&](double v) { return h - b - (std::log10(std::max(v, 1.0)) / ly) * (h - b - t); };
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  f << "<text x=\"" << l << "\" y=\"18\" font-weight=\"bold\">planning time per robot [us] vs team size (log-log)</text>\n";
  f << "<line x1=\"" << l << "\" y1=\"" << h - b << "\" x2=\"" << w - r << "\" y2=\"" << h - b << "\" stroke=\"black\"/>\n";
  f << "<line x1=\"" << l << "\" y1=\"" << t << "\" x2=\"" << l << "\" y2=\"" << h - b << "\" stroke=\"black\"/>\n";
  for (int n = 8; n <= 1024; n *= 2) f << "<text x=\"" << X(n) - 8 << "\" y=\"" << h - b + 16 << "\">" << n << "</text>\n";
  for (int e = 0; e <= static_cast<int>(ly); ++e) {
    f << "<text x=\"8\" y=\"" << Y(std::pow(10.0, e)) + 4 << "\">1e" << e << "</text>\n";
  }
  f << "<text x=\"" << (w / 2) << "\" y=\"" << h - 12 << "\">robots</text>\n";
  auto poly = [&](const std::vector<std::pair<int, double>>& pts, const char* colour, const char* name, double ly0) {
    f << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (const auto& [n, v] : pts) f << X(n) << "," << Y(v) << " ";
    f << "\"/>\n";
    for (const auto& [n, v] : pts) f << "<circle cx=\"" << X(n) << "\" cy=\"" << Y(v) << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    f << "<text x=\"" << w - 170 << "\" y=\"" << ly0 << "\" fill=\"" << colour << "\">" << name << "</text>\n";
  };
  poly(eta, "#cc3300", "ETA per robot (median)", 40);
  if (!cgo.empty()) poly(cgo, "#3366cc", "CGO per period (median)", 55);
  f << "</svg>\n";
}

const char* kUsage =
    "usage: eta_bench [--json FILE] [--quick] [--scaling-svg FILE]\n"
    "  --json FILE         the figures as JSON (scripts/results.py bench reads it)\n"

    "  --quick             fewer periods and no 512/1024-robot scaling runs (smoke test)\n"
    "  --scaling-svg FILE  the scaling plot (default: scaling.svg next to the JSON, else none)\n";

}  // namespace

int main(int argc, char** argv) {
  std::string json_file, svg_file;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--json" && i + 1 < argc) {
      json_file = argv[++i];
    } else if (a == "--scaling-svg" && i + 1 < argc) {
      svg_file = argv[++i];
    } else if (a == "--quick") {
      quick = true;
    } else {
      std::cerr << "eta_bench: unknown or incomplete option '" << a << "' (see --help)\n";
      return 2;
    }
  }
  if (svg_file.empty() && !json_file.empty()) {
    const auto slash = json_file.find_last_of('/');
    svg_file = (slash == std::string::npos ? std::string() : json_file.substr(0, slash + 1)) + "scaling.svg";
  }
  std::printf("eta_bench (host: this machine; times are wall clock, single thread)\n\n");

  // ---- paper scenario: ETA vs CGO in one run ----
  Scenario paper;
  if (!parse_scenario(paper_scenario_text(), paper).empty()) return 1;
  paper.name = "paper";
  const std::string tmp = "/tmp/eta_bench_" + std::to_string(static_cast<long>(now_s()));
  mkdir(tmp.c_str(), 0755);
  SimOptions o;
  o.steps = quick ? 2 : 5;
  o.export_dir = tmp;
  MethodResult eta_r, cgo_r;
  if (!run_method(paper, Method::IntDirTgt, o, eta_r).empty() || !run_method(paper, Method::Cgo, o, cgo_r).empty()) return 1;
  std::vector<double> nodes, pivots;
  int status_hist[static_cast<int>(eta::milp::MilpStatus::kCount)] = {};
  for (const auto& g : eta_r.solves) {
    nodes.push_back(g.nodes);
    pivots.push_back(g.pivots);
    ++status_hist[static_cast<int>(g.status)];
  }
  const double eta_med = median(eta_r.plan_us), cgo_med = median(cgo_r.plan_us);
  std::printf("paper scenario, %d periods, ETA with target assignment (Planner<DefaultConfig> capacity) and CGO, same run:\n", o.steps);
  std::printf("  ETA per-robot planning (local solve + update): median %.0f us, p90 %.0f us, max %.0f us (%zu calls)\n", eta_med,
              pct(eta_r.plan_us, 0.9), pct(eta_r.plan_us, 1.0), eta_r.plan_us.size());
  std::printf("  local solves: nodes median %.0f max %.0f, pivots median %.0f max %.0f; status:", median(nodes), pct(nodes, 1.0),
              median(pivots), pct(pivots, 1.0));
  for (int k = 0; k < static_cast<int>(eta::milp::MilpStatus::kCount); ++k) {
    if (status_hist[k] != 0) std::printf(" %s %d", eta::milp::to_string(static_cast<eta::milp::MilpStatus>(k)), status_hist[k]);
  }
  std::printf("\n  CGO per period (one group solve, %u-node limit): median %.0f us, max %.0f us\n", o.cgo_nodes, cgo_med,
              pct(cgo_r.plan_us, 1.0));
  const double cgo_over_eta = eta_med > 0 ? cgo_med / eta_med : 0;
  std::printf("  cgo_over_eta (median CGO time / median ETA per-robot time): %.0f\n\n", cgo_over_eta);

  // ---- eta's solver vs CBC on the same MILPs ----
  std::optional<double> cbc_ratio;
  std::size_t cbc_compared = 0, cbc_agree = 0, cbc_total = 0;
  if (cbc_available()) {
    struct Set {
      const char* label;
      std::string dir, pattern;
      std::uint32_t nodes;
      double cbc_s;
      std::optional<double>* ratio;
    };
    const Set sets[] = {{"local (full local problem, steps 1, 3, 5)", tmp, "step[135]_*robot*.mps", 1000, 10, &cbc_ratio},
                        {"CGO (8 robots)", tmp, "*cgo*.mps", 100, 20, nullptr}};
    for (const Set& set : sets) {
      const auto rows = cbc_side_by_side(set.dir, set.pattern, set.nodes, set.cbc_s);
      std::vector<double> ratios;
      std::size_t both = 0, agree = 0;
      double eta_time = 0, cbc_time = 0;
      for (const auto& r : rows) {
        eta_time += r.eta_s;
        cbc_time += r.cbc_s;
        if (!r.both_optimal) continue;
        ++both;
        agree += r.agree ? 1 : 0;
        if (r.eta_s > 0) ratios.push_back(r.cbc_s / r.eta_s);
      }
      cbc_compared += both;
      cbc_agree += agree;
      cbc_total += rows.size();
      std::printf("eta (%u-node limit) vs CBC, %s MILPs: %zu, proven optimal by both %zu, same optimum %zu; "
                  "median CBC/eta time where both proved %.1f; total time eta %.1f s, CBC %.1f s\n",
                  set.nodes, set.label, rows.size(), both, agree, median(ratios), eta_time, cbc_time);
      if (set.ratio != nullptr && !ratios.empty()) *set.ratio = median(ratios);
    }
    std::printf("\n");
  } else {
    std::printf("CBC not available: no side-by-side figures\n\n");
  }
  std::system(("rm -rf " + tmp).c_str());

  // ---- scaling at constant density ----
  std::printf("scaling (generated scenarios, constant density, Planner<DefaultConfig> capacity, %s):\n", quick ? "3 periods" : "5 periods");
  std::printf("%8s %16s %16s %12s %14s\n", "robots", "eta_us_median", "frames/robot", "cgo_us", "wall_s");
  struct ScaleRow {
    int robots;
    double eta_us, frames;
    std::optional<double> cgo_us;
    double wall;
  };
  std::vector<ScaleRow> scale;
  const std::vector<int> sizes = quick ? std::vector<int>{8, 32, 128} : std::vector<int>{8, 32, 128, 512, 1024};
  for (int n : sizes) {
    const Scenario g = generated_scenario(static_cast<std::size_t>(n), 1);
    SimOptions so;
    so.steps = quick ? 3 : 5;
    MethodResult r;
    const double t0 = now_s();
    const std::string e = run_method(g, Method::IntDirTgt, so, r);
    const double wall = now_s() - t0;
    if (!e.empty()) {
      std::printf("%8d  failed: %s\n", n, e.c_str());
      continue;
    }
    ScaleRow row{n, median(r.plan_us), r.frames_per_robot_period, std::nullopt, wall};
    if (n <= static_cast<int>(eta::kMaxRobots)) {  // one CGO problem holds at most ETA_MAX_ROBOTS robots
      MethodResult c;
      SimOptions co = so;
      if (run_method(g, Method::Cgo, co, c).empty()) row.cgo_us = median(c.plan_us);
    }
    std::printf("%8d %16.0f %16.2f %12s %14.1f\n", n, row.eta_us, row.frames, num_or_null(row.cgo_us, 0).c_str(), wall);
    scale.push_back(row);
  }
  double wall_1024 = -1;
  if (!quick) {
    const Scenario g = generated_scenario(1024, 1);
    SimOptions so;
    so.steps = 20;
    MethodResult r;
    const double t0 = now_s();
    if (run_method(g, Method::IntDirTgt, so, r).empty()) wall_1024 = now_s() - t0;
    std::printf("1024 robots, 20 periods simulated in %.1f s (per-robot median %.0f us)\n", wall_1024, median(r.plan_us));
  }
  if (!svg_file.empty()) {
    std::vector<std::pair<int, double>> e, c;
    for (const auto& s : scale) {
      e.emplace_back(s.robots, s.eta_us);
      if (s.cgo_us) c.emplace_back(s.robots, *s.cgo_us);
    }
    write_scaling_svg(svg_file, e, c);
    std::printf("scaling plot: %s\n", svg_file.c_str());
  }

  if (!json_file.empty()) {
    std::ofstream f(json_file);
    f << "{\n  \"eta_plan_us_median\": " << num_or_null(eta_med) << ",\n  \"eta_plan_us_p90\": " << num_or_null(pct(eta_r.plan_us, 0.9))
      << ",\n  \"eta_plan_us_max\": " << num_or_null(pct(eta_r.plan_us, 1.0)) << ",\n  \"cgo_us_median\": " << num_or_null(cgo_med)
      << ",\n  \"cgo_over_eta\": " << num_or_null(cgo_over_eta) << ",\n  \"cbc_over_eta_solver\": " << num_or_null(cbc_ratio)
      << ",\n  \"cbc_instances\": " << cbc_total
      << ",\n  \"cbc_both_optimal\": " << cbc_compared << ",\n  \"cbc_same_optimum\": " << cbc_agree
      << ",\n  \"scaling\": [";
    for (std::size_t k = 0; k < scale.size(); ++k) {
      const auto& s = scale[k];
      f << (k ? ", " : "") << "{\"robots\": " << s.robots << ", \"eta_plan_us_median\": " << num_or_null(s.eta_us)
        << ", \"frames_per_robot_period\": " << num_or_null(s.frames, 2) << ", \"cgo_us\": " << num_or_null(s.cgo_us) << "}";
    }
    f << "],\n  \"wall_s_1024_robots_20_periods\": " << (wall_1024 < 0 ? std::string("null") : num_or_null(wall_1024)) << "\n}\n";
    std::printf("wrote %s\n", json_file.c_str());
  }
  return 0;
}
