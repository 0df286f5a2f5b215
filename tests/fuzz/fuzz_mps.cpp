// libFuzzer target: any text as an MPS file, then loaded into a fixed-capacity problem and
// solved under a small node limit (errors must be reported, never crash).
#include <cstddef>
#include <cstdint>
#include <string>

#include "eta/milp/solver.hpp"
#include "eta/sim/milp_io.hpp"

namespace {
eta::milp::Problem<double, 64, 128, 1024> g_problem;
eta::milp::Workspace<double, 64, 128, 1024, 64> g_workspace;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  eta::sim::HostMilp m;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!eta::sim::read_mps(text, m).empty()) return 0;
  auto p = g_problem.view();
  if (eta::sim::load(m, p) != eta::Status::Ok) return 0;
  eta::milp::Settings<double> s;
  s.max_nodes = 20;
  s.max_iterations = 2000;
  (void)eta::milp::solve(p, g_workspace.view(), s);
  return 0;
}
