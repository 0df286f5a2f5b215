// Seeded random MILPs shaped like eta's local problems, solved by eta (double) and by CBC in the
// same process: the same status and the same optimal objective.
#include <doctest/doctest.h>

#include <cmath>

#include "eta/sim/cbc_bridge.hpp"
#include "eta/sim/random_milp.hpp"
#include "eta/milp/solver.hpp"

namespace {
eta::milp::Problem<double, 64, 128, 1024> g_problem;
eta::milp::Workspace<double, 64, 128, 1024, 20000> g_workspace;
}  // namespace

TEST_SUITE("cbc") {
  TEST_CASE("CBC is available to the host tests") {
    INFO("CI installs coinor-libcbc-dev; without it the cross-check cannot run");
    CHECK(eta::sim::cbc_available());
  }

  TEST_CASE("300 random local-sized MILPs: eta and CBC agree") {
    if (!eta::sim::cbc_available()) return;  // reported by the test above
    int optimal = 0, infeasible = 0;
    for (std::uint64_t seed = 1; seed <= 300; ++seed) {
      auto p = g_problem.view();
      REQUIRE(eta::sim::random_milp(seed, eta::sim::RandomMilpShape{}, p) == eta::Status::Ok);
      const auto r = eta::milp::solve(p, g_workspace.view(), eta::milp::Settings<double>{});
      const auto c = eta::sim::solve_with_cbc(p);
      CAPTURE(seed);
      REQUIRE((c.optimal || c.infeasible));
      if (c.infeasible) {
        ++infeasible;
        CHECK(r.status == eta::milp::MilpStatus::Infeasible);
        continue;
      }
      ++optimal;
      REQUIRE(r.status == eta::milp::MilpStatus::Optimal);
      CHECK(std::fabs(r.objective - c.objective) <= 1e-6 * std::max(1.0, std::fabs(c.objective)));
    }
    MESSAGE("optimal " << optimal << ", infeasible " << infeasible);
    CHECK(optimal >= 200);
    CHECK(infeasible >= 5);
  }
}
