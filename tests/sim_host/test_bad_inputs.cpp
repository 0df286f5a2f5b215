// The bad-input corpus (tests/data): every malformed scenario gets its exact message, and inputs
// that once crashed a fuzz target (tests/fuzz) stay fixed.
#include <doctest/doctest.h>

#include <dirent.h>

#include <fstream>
#include <string>
#include <vector>

#include "eta/sim/milp_io.hpp"
#include "eta/sim/scenario.hpp"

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

  TEST_CASE("fuzz regressions: white space other than blanks and tabs is a blank line in MPS") {
    eta::sim::HostMilp m;
    CHECK(eta::sim::read_mps_file(ETA_TEST_DATA_DIR "/mps_regress/vertical_tab.mps", m) == "");
    CHECK(m.rows.size() == 1);
    CHECK(m.cols.size() == 1);
  }
}
