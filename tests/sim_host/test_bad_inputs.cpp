// The bad-input corpus (tests/data): every malformed scenario gets its exact message, and inputs
// that once crashed a fuzz target (tests/fuzz) stay fixed.
#include <doctest/doctest.h>

#include <dirent.h>

#include <cstdio>

#include <fstream>
#include <string>
#include <vector>

#include "../support/test_bus.hpp"
#include "eta/planner/planner.hpp"
#include "eta/sim/milp_io.hpp"
#include "eta/sim/scenario.hpp"
#include "eta/sim/simulator.hpp"

namespace {
std::vector<std::string> files_with(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > ext.size() && n.compare(n.size() - ext.size(), ext.size(), ext) == 0) out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return out;
}
}  // namespace

TEST_SUITE("bad input") {
  TEST_CASE("every malformed scenario in the corpus gets its exact message") {
    const auto files = files_with(ETA_TEST_DATA_DIR "/bad_scenarios", ".scn");
    REQUIRE(files.size() >= 8);
    for (const auto& f : files) {
      CAPTURE(f);
      std::ifstream e(f.substr(0, f.size() - 4) + ".expect");
      std::string expect;
      REQUIRE(std::getline(e, expect));
      eta::sim::Scenario s;
      s.name = "untouched";
      CHECK(eta::sim::load_scenario(f, s) == f + ": " + expect);
      CHECK(s.name == "untouched");  // no partial state on failure
    }
  }

  TEST_CASE("every malformed frame in the corpus is dropped for its reason and changes nothing") {
    const auto files = files_with(ETA_TEST_DATA_DIR "/bad_frames", ".frame");
    REQUIRE(files.size() >= 15);
    static eta::test::TestBus<2> bus;
    static eta::planner::Planner<eta::planner::DefaultConfig> planner;
    using T = eta::Scalar;
    for (const auto& f : files) {
      CAPTURE(f);
      std::string bytes;
      if (FILE* in = std::fopen(f.c_str(), "rb")) {
        char buf[512];
        const std::size_t n = std::fread(buf, 1, sizeof buf, in);
        bytes.assign(buf, n);
        std::fclose(in);
      }
      std::ifstream e(f.substr(0, f.size() - 6) + ".expect");
      std::string expect;
      REQUIRE(std::getline(e, expect));
      REQUIRE(planner.init(bus.radio(0), eta::planner::PlannerSettings{}) == eta::Status::Ok);
      REQUIRE(planner.begin_period(1, eta::model::Robot<T>{0, {1, 1}, 1, 1, 4}, eta::model::Rect<T>{{0, 0}, {12, 12}}, 4) ==
              eta::Status::Ok);
      REQUIRE(bus.inject(0, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
      CHECK(planner.receive() == 0);
      std::size_t reason = 0, total = 0;
      for (std::size_t d = 0; d < static_cast<std::size_t>(eta::wire::Drop::kCount); ++d) {
        total += planner.telemetry().dropped[d];
        if (planner.telemetry().dropped[d] != 0) reason = d;
      }
      CHECK(total == 1);
      CHECK(std::string(eta::wire::to_string(static_cast<eta::wire::Drop>(reason))) == expect);
      CHECK(planner.targets().size() == 0);
      CHECK(planner.obstacles().size() == 0);
      REQUIRE(planner.plan() == eta::Status::Ok);
      CHECK(planner.neighbours().size() == 0);
    }
  }

  TEST_CASE("a world past the stores runs, and more obstacles near one robot than the path search holds stops it") {
    std::string text = "eta-scenario 1\nbox 0 0 100 100\nrobot 0 1 1 1 1 3\n";
    for (std::size_t k = 0; k <= eta::kMaxObstacles; ++k) {  // one more than a planner holds, far away
      const double x = 0.3 * static_cast<double>(k) + 0.5;
      text += "obstacle " + std::to_string(x) + " 50 " + std::to_string(x + 0.2) + " 51\n";
    }
    eta::sim::Scenario s;
    REQUIRE(eta::sim::parse_scenario(text, s) == "");
    eta::sim::SimOptions o;
    o.steps = 3;
    eta::sim::MethodResult r;
    CHECK(eta::sim::run_method(s, eta::sim::Method::IntDirTgt, o, r) == "");
    CHECK(r.steps.size() == 3);
    CHECK_FALSE(r.partial);
    CHECK(r.violations == 0);
    // The same obstacles around the robot's path: the ground truth cannot check its moves.
    std::string near = "eta-scenario 1\nbox 0 0 100 100\nrobot 0 1 0.2 1 1 3\n";
    const double pitch = 3.0 / static_cast<double>(eta::kMaxObstacles + 1);  // all within x 0.5..3.5: in the 4 m reach
    for (std::size_t k = 0; k <= eta::kMaxObstacles; ++k) {
      const double x = pitch * static_cast<double>(k) + 0.5;
      near += "obstacle " + std::to_string(x) + " 1 " + std::to_string(x + pitch / 2) + " 2\n";
    }
    REQUIRE(eta::sim::parse_scenario(near, s) == "");
    const std::string e = eta::sim::run_method(s, eta::sim::Method::IntDirTgt, o, r);
    CHECK(e == "ground truth: more obstacles within one robot's reach than the exact path search holds (ETA_MAX_OBSTACLES)");
    CHECK(r.steps.empty());  // it happened in the first step: nothing to keep
    // More target ids than the wire carries is refused with its reason.
    std::string many = "eta-scenario 1\nbox 0 0 10 10\nrobot 0 1 1 1 1 3\n";
    for (int k = 0; k < 256; ++k) many += "target " + std::to_string(k) + " 1 0 1 - 5 5\n";
    REQUIRE(eta::sim::parse_scenario(many, s) == "");
    s.targets.push_back(s.targets.back());
    CHECK(eta::sim::run_method(s, eta::sim::Method::IntDirTgt, o, r) == "more than 256 targets (target ids are 0..255)");
  }

  TEST_CASE("fuzz regressions: white space other than blanks and tabs is a blank line in MPS") {
    eta::sim::HostMilp m;
    CHECK(eta::sim::read_mps_file(ETA_TEST_DATA_DIR "/mps_regress/vertical_tab.mps", m) == "");
    CHECK(m.rows.size() == 1);
    CHECK(m.cols.size() == 1);
  }
}
