// eta_bench_milp: solver benchmark. Reports (does not judge):
//  - sizeof of the problem and workspace for each capacity configuration the project uses;
//  - per-instance time, nodes and pivots on the shared Netlib / MIPLIB 3 instances;
//  - random MILPs shaped like local problems: eta (float, MCU capacity; double) vs CBC in the same
//    process, with time ratios and objective agreement.
// usage: eta_bench_milp [--data DIR] [--instances N] [--json FILE] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "eta/config.hpp"
#include "eta/model/geometry.hpp"
#include "eta/sim/cbc_bridge.hpp"
#include "eta/sim/host_capacity.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/random_milp.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using LocalProblemF = eta::milp::Problem<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz>;
using LocalWorkspaceF =
    eta::milp::Workspace<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz, eta::kMilpMaxNodes>;
using LocalProblemD = eta::milp::Problem<double, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz>;
using LocalWorkspaceD =
    eta::milp::Workspace<double, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz, eta::kMilpMaxNodes>;

LocalProblemF g_pf;
LocalWorkspaceF g_wf;
LocalProblemD g_pd;
LocalWorkspaceD g_wd;
eta::sim::HostProblem g_host_problem;
eta::sim::HostWorkspace g_host_workspace;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

template <typename F>
double time_us(F&& f, int reps) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    f();
    const auto t1 = Clock::now();
    best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::string(ETA_SHARED_DATA_DIR);
  std::string json_path;
  int instances = 200;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) data = argv[++i];
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--instances" && i + 1 < argc) instances = std::atoi(argv[++i]);
    else if (a == "--quick") quick = true;
    else {
      std::fprintf(stderr, "eta_bench_milp: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (quick) instances = std::min(instances, 30);

  std::printf("== Memory (bytes)\n");
  std::printf("%-46s %10s %10s\n", "configuration", "problem", "workspace");
  std::printf("local, float (default MCU): R%zu C%zu N%zu (+NZ%zu)%*s %10zu %10zu\n", eta::kMilpMaxRows, eta::kMilpMaxCols,
              eta::kMilpMaxNodes, eta::kMilpMaxNnz, 4, "", sizeof(LocalProblemF), sizeof(LocalWorkspaceF));
  std::printf("%-46s %10zu %10zu\n", "local, double", sizeof(LocalProblemD), sizeof(LocalWorkspaceD));
  std::printf("%-46s %10zu %10zu\n", "host tools, double: R512 C1024 N262144", sizeof(eta::sim::HostProblem),
              sizeof(eta::sim::HostWorkspace));
  std::printf("%-46s %10zu %10zu\n", "model: World<float> / PathWorkspace<float>", sizeof(eta::model::World<float>),
              sizeof(eta::model::PathWorkspace<float>));

  std::printf("float workspace by row capacity (C = R/2 columns, NZ = 4R nonzeros, 100 nodes):");
  std::printf(" R64 %zu, R128 %zu, R256 %zu, R512 %zu, R1024 %zu\n",
              sizeof(eta::milp::Workspace<float, 64, 32, 256, 100>), sizeof(eta::milp::Workspace<float, 128, 64, 512, 100>),
              sizeof(eta::milp::Workspace<float, 256, 128, 1024, 100>), sizeof(eta::milp::Workspace<float, 512, 256, 2048, 100>),
              sizeof(eta::milp::Workspace<float, 1024, 512, 4096, 100>));

  // Random local-shaped MILPs: eta float / eta double / CBC.
  std::vector<double> tf, td, tc, ratio, nodes, pivots;
  int agree = 0, compared = 0, float_ok = 0;
  int histogram[static_cast<int>(eta::milp::MilpStatus::kCount)] = {};
  const bool cbc = eta::sim::cbc_available();
  for (int s = 1; s <= instances; ++s) {
    auto pd = g_pd.view();
    auto pf = g_pf.view();
    (void)eta::sim::random_milp(static_cast<std::uint64_t>(s), eta::sim::RandomMilpShape{}, pd);
    (void)eta::sim::random_milp(static_cast<std::uint64_t>(s), eta::sim::RandomMilpShape{}, pf);
    eta::milp::Result<double> rd{};
    eta::milp::Result<float> rf{};
    const int reps = 3;
    td.push_back(time_us([&] { rd = eta::milp::solve(pd, g_wd.view(), eta::milp::Settings<double>{}); }, reps));
    tf.push_back(time_us([&] { rf = eta::milp::solve(pf, g_wf.view(), eta::milp::Settings<float>{}); }, reps));
    ++histogram[static_cast<int>(rd.status)];
    nodes.push_back(rd.nodes);
    pivots.push_back(rd.iterations);
    if (rf.status == rd.status &&
        (rd.status != eta::milp::MilpStatus::Optimal ||
         std::fabs(static_cast<double>(rf.objective) - rd.objective) <= 1e-3 * std::max(1.0, std::fabs(rd.objective)))) {
      ++float_ok;
    }
    if (cbc) {
      eta::sim::CbcOutcome c;
      const double t = time_us([&] { c = eta::sim::solve_with_cbc(pd); }, 1);
      tc.push_back(t);
      ratio.push_back(t / td.back());
      ++compared;
      const bool same = (c.infeasible && rd.status == eta::milp::MilpStatus::Infeasible) ||
                        (c.optimal && rd.status == eta::milp::MilpStatus::Optimal &&
                         std::fabs(c.objective - rd.objective) <= 1e-6 * std::max(1.0, std::fabs(c.objective)));
      agree += same ? 1 : 0;
    }
  }
  std::printf("\n== %d random local-shaped MILPs (4-16 continuous, 6-36 binary, 0-3 integer columns, 5-30 rows)\n",
              instances);
  std::printf("%-28s %10s %10s %10s %10s\n", "", "median", "p90", "max", "unit");
  std::printf("%-28s %10.1f %10.1f %10.1f %10s\n", "eta float (MCU capacity)", percentile(tf, .5), percentile(tf, .9),
              percentile(tf, 1), "us");
  std::printf("%-28s %10.1f %10.1f %10.1f %10s\n", "eta double", percentile(td, .5), percentile(td, .9),
              percentile(td, 1), "us");
  std::printf("%-28s %10.0f %10.0f %10.0f %10s\n", "eta nodes", percentile(nodes, .5), percentile(nodes, .9),
              percentile(nodes, 1), "");
  std::printf("%-28s %10.0f %10.0f %10.0f %10s\n", "eta pivots", percentile(pivots, .5), percentile(pivots, .9),
              percentile(pivots, 1), "");
  std::printf("float agrees with double on %d of %d\nstatus (double, MCU node pool):", float_ok, instances);
  for (int k = 0; k < static_cast<int>(eta::milp::MilpStatus::kCount); ++k) {
    if (histogram[k] != 0) std::printf(" %s %d", eta::milp::to_string(static_cast<eta::milp::MilpStatus>(k)), histogram[k]);
  }
  std::printf("\n");
  if (cbc) {
    std::printf("%-28s %10.1f %10.1f %10.1f %10s\n", "CBC (C API, same process)", percentile(tc, .5),
                percentile(tc, .9), percentile(tc, 1), "us");
    std::printf("%-28s %10.1f %10.1f %10.1f %10s\n", "CBC time / eta double time", percentile(ratio, .5),
                percentile(ratio, .1), percentile(ratio, 0), "x (p10=worst 10%)");
    std::printf("eta and CBC agree on %d of %d (status and optimum)\n", agree, compared);
  } else {
    std::printf("CBC: not built in (install coinor-libcbc-dev and reconfigure)\n");
  }

  // Public instances.
  struct Row {
    std::string name;
    std::string status;
    double objective, time;
    unsigned nodes, pivots;
  };
  std::vector<Row> rows;
  const char* files[] = {"netlib/afiro",   "netlib/sc50a",  "netlib/sc105",  "netlib/adlittle", "netlib/blend",
                         "netlib/kb2",     "netlib/recipe", "netlib/share2b", "netlib/stocfor1", "netlib/scagr7",
                         "netlib/boeing2", "netlib/israel", "netlib/brandy", "miplib3/flugpl",  "miplib3/p0033",
                         "miplib3/mod008", "miplib3/misc03", "miplib3/p0201", "miplib3/rgn",    "miplib3/stein27",
                         "miplib3/bell5",  "miplib3/lseu",  "miplib3/egout"};
  std::printf("\n== Shared instances (eta, double, host capacity, node limit %u)\n", quick ? 2000u : 100000u);
  std::printf("%-10s %-22s %16s %9s %9s %12s\n", "instance", "status", "objective", "nodes", "pivots", "time_ms");
  for (const char* f : files) {
    eta::sim::HostMilp m;
    if (!eta::sim::read_mps_file(data + "/" + f + ".mps", m).empty()) continue;
    auto p = g_host_problem.view();
    if (eta::sim::load(m, p) != eta::Status::Ok) continue;
    eta::milp::Settings<double> s;
    s.max_nodes = quick ? 2000u : 100000u;
    eta::milp::Result<double> r{};
    const double t = time_us([&] { r = eta::milp::solve(p, g_host_workspace.view(), s); }, 1);
    const std::string name = std::string(f).substr(std::string(f).find('/') + 1);
    rows.push_back({name, eta::milp::to_string(r.status), r.objective, t, r.nodes, r.iterations});
    std::printf("%-10s %-22s %16.8g %9u %9u %12.1f\n", name.c_str(), eta::milp::to_string(r.status), r.objective,
                r.nodes, r.iterations, t / 1000.0);
  }

  if (!json_path.empty()) {
    std::ofstream js(json_path);
    js << "{\n  \"sizeof\": {\"local_float_problem\": " << sizeof(LocalProblemF)
       << ", \"local_float_workspace\": " << sizeof(LocalWorkspaceF) << ", \"local_double_workspace\": "
       << sizeof(LocalWorkspaceD) << ", \"host_workspace\": " << sizeof(eta::sim::HostWorkspace) << "},\n";
    js << "  \"random_local\": {\"instances\": " << instances << ", \"eta_float_us_median\": " << percentile(tf, .5)
       << ", \"eta_double_us_median\": " << percentile(td, .5) << ", \"eta_double_us_p90\": " << percentile(td, .9)
       << ", \"cbc_us_median\": " << (cbc ? percentile(tc, .5) : -1) << ", \"cbc_over_eta_median\": "
       << (cbc ? percentile(ratio, .5) : -1) << ", \"agree\": " << agree << ", \"compared\": " << compared << "},\n";
    js << "  \"instances\": [\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      js << "    {\"name\": \"" << rows[i].name << "\", \"status\": \"" << rows[i].status << "\", \"objective\": "
         << rows[i].objective << ", \"nodes\": " << rows[i].nodes << ", \"pivots\": " << rows[i].pivots
         << ", \"time_us\": " << rows[i].time << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    js << "  ]\n}\n";
  }
  return 0;
}
