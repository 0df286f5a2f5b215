// MPS reading (free and fixed), loading, and round trips through the MPS and LP writers.
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>

#include "eta/sim/host_capacity.hpp"
#include "eta/sim/milp_io.hpp"

namespace {
const char* kSmall = R"(NAME          SMALL
* a comment
ROWS
 N  COST
 L  LIM1
 G  LIM2
 E  MYEQN
 E  RNGE
COLUMNS
    MARKER                 'MARKER'                 'INTORG'
    X1        COST         1.0   LIM1         1.0
    X1        LIM2         1.0
    MARKER                 'MARKER'                 'INTEND'
    X2        COST         2.0   LIM1         1.0
    X2        MYEQN       -1.0   RNGE         1.0
    X3        COST        -1.0   MYEQN        1.0
RHS
    RHS       COST        -5.0
    RHS       LIM1         4.0   LIM2         1.0
    RHS       MYEQN        7.0   RNGE         2.0
RANGES
    RNG       RNGE        -1.5   LIM1         2.5
BOUNDS
 UP BND       X1           4.0
 MI BND       X2
 UP BND       X2           1.0
 FR BND       X3
ENDATA
)";

eta::sim::HostProblem g_problem;
}  // namespace

TEST_SUITE("milp_io") {
  TEST_CASE("free MPS with markers, ranges, bounds and an objective constant") {
    eta::sim::HostMilp m;
    REQUIRE(eta::sim::read_mps(kSmall, m).empty());
    CHECK(m.name == "SMALL");
    REQUIRE(m.cols.size() == 3);
    REQUIRE(m.rows.size() == 4);
    CHECK(m.cols[0].integer);
    CHECK_FALSE(m.cols[1].integer);
    CHECK(m.cols[0].ub == 4.0);
    CHECK(std::isinf(m.cols[1].lb));
    CHECK(m.cols[1].ub == 1.0);
    CHECK(std::isinf(m.cols[2].lb));
    CHECK(m.objective_offset == 5.0);
    CHECK(m.rows[0].lo == 1.5);  // L row with range 2.5: [4 - 2.5, 4]
    CHECK(m.rows[0].hi == 4.0);
    CHECK(m.rows[1].lo == 1.0);
    CHECK(std::isinf(m.rows[1].hi));
    CHECK(m.rows[2].lo == 7.0);
    CHECK(m.rows[2].hi == 7.0);
    CHECK(m.rows[3].lo == 0.5);  // E row with negative range: [2 - 1.5, 2]
    CHECK(m.rows[3].hi == 2.0);
    CHECK(m.rows[0].entries.size() == 2);
  }

  TEST_CASE("fixed MPS with blanks inside names") {
    // Fixed fields start in columns 2, 5, 15, 25, 40 and 50 (1-based).
    const auto fields = [](std::initializer_list<const char*> f) {
      static const std::size_t kStart[] = {1, 4, 14, 24, 39, 49};
      std::string line;
      std::size_t i = 0;
      for (const char* v : f) {
        line.resize(kStart[i++], ' ');
        line += v;
      }
      return line + "\n";
    };
    const std::string fixed = "NAME          FIXED\nROWS\n" + fields({"N", "OBJ"}) + fields({"L", "ROW A"}) +
                              "COLUMNS\n" + fields({"", "COL ONE", "OBJ", "-1.0", "ROW A", "1.0"}) + "RHS\n" +
                              fields({"", "RHS", "ROW A", "3.0"}) + "ENDATA\n";
    eta::sim::HostMilp m;
    const std::string err = eta::sim::read_mps(fixed, m);
    INFO(err);
    REQUIRE(err.empty());
    REQUIRE(m.cols.size() == 1);
    CHECK(m.cols[0].name == "COL ONE");
    CHECK(m.rows[0].hi == 3.0);
  }

  TEST_CASE("malformed MPS gets a line-numbered error") {
    eta::sim::HostMilp m;
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\n X  BAD\nCOLUMNS\nENDATA\n", m) == "line 3: unknown row type 'X'");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ abc\nENDATA\n", m) == "line 4: bad number 'abc'");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X NOPE 1\nENDATA\n", m) == "line 4: unknown row 'NOPE'");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ 1\n", m) == "line 4: missing ENDATA");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ 1\nBOUNDS\n UP BND Y 1\nENDATA\n", m) ==
          "line 6: unknown column 'Y'");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ 1\nBOUNDS\n SC BND X 1\nENDATA\n", m) ==
          "line 6: unsupported bound type 'SC'");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ nan\nENDATA\n", m) == "line 4: bad number 'nan'");
    // Found by the fuzzer: one short field in BOUNDS (its fixed-format reading has no fields at all).
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ 1\nBOUNDS\n   1\nENDATA\n", m) ==
          "line 6: BOUNDS line needs a type, a column and a value");
    CHECK(eta::sim::read_mps("ROWS\n N OBJ\nCOLUMNS\n    X OBJ 1\nRHS\n   1\nENDATA\n", m) ==
          "line 6: RHS/RANGES line needs (row, value) pairs");
    CHECK(eta::sim::read_mps("GARBAGE\n", m) == "line 1: unknown section 'GARBAGE'");
    CHECK(eta::sim::read_mps_file("/nonexistent/x.mps", m) == "/nonexistent/x.mps: cannot open");
  }

  TEST_CASE("write_mps then read_mps gives back the same problem") {
    eta::sim::HostMilp m;
    REQUIRE(eta::sim::read_mps(kSmall, m).empty());
    auto p = g_problem.view();
    REQUIRE(eta::sim::load(m, p) == eta::Status::Ok);
    std::ostringstream os;
    eta::sim::write_mps(static_cast<const eta::milp::ProblemView<double>&>(p), os, &m);
    eta::sim::HostMilp back;
    const std::string err = eta::sim::read_mps(os.str(), back);
    INFO(err << "\n" << os.str());
    REQUIRE(err.empty());
    REQUIRE(back.cols.size() == m.cols.size());
    REQUIRE(back.rows.size() == m.rows.size());
    CHECK(back.objective_offset == m.objective_offset);
    for (std::size_t j = 0; j < m.cols.size(); ++j) {
      CHECK(back.cols[j].lb == m.cols[j].lb);
      CHECK(back.cols[j].ub == m.cols[j].ub);
      CHECK(back.cols[j].cost == m.cols[j].cost);
      CHECK(back.cols[j].integer == m.cols[j].integer);
    }
    for (std::size_t i = 0; i < m.rows.size(); ++i) {
      CHECK(back.rows[i].lo == m.rows[i].lo);
      CHECK(back.rows[i].hi == m.rows[i].hi);
      CHECK(back.rows[i].entries == m.rows[i].entries);
    }
  }

  TEST_CASE("LP format names every row, bound and integer column") {
    eta::sim::HostMilp m;
    REQUIRE(eta::sim::read_mps(kSmall, m).empty());
    auto p = g_problem.view();
    REQUIRE(eta::sim::load(m, p) == eta::Status::Ok);
    std::ostringstream os;
    eta::sim::write_lp(static_cast<const eta::milp::ProblemView<double>&>(p), os, &m);
    const std::string lp = os.str();
    CHECK(lp.find("Minimize") == 0);
    CHECK(lp.find("LIM1_lo:") != std::string::npos);
    CHECK(lp.find("LIM1_hi:") != std::string::npos);
    CHECK(lp.find("MYEQN: - 1 X2 + 1 X3 = 7") != std::string::npos);
    CHECK(lp.find("X3 free") != std::string::npos);
    CHECK(lp.find("General\n X1\n") != std::string::npos);
    CHECK(lp.find("5 eta_one") != std::string::npos);
  }
}
