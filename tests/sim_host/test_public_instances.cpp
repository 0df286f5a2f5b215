// Every Netlib LP and MIPLIB 3 instance of tests/data/public against its reference optimum
// (tests/data/public/README.md). Solved with the host capacity in double, under a node limit:
// an instance reported optimal must match to 1e-6 relative; one stopped by the limit must say
// so honestly (incumbent feasible and not better than the optimum, bound not above it).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "eta/sim/host_capacity.hpp"
#include "eta/sim/milp_io.hpp"

namespace {

struct Reference {
  const char* file;
  const char* optimum;  ///< as printed in the README (its last digit bounds the tolerance)
  bool must_be_proven;  ///< solved to optimality well within the node limit today
};

// Reference optima as listed in tests/data/public/README.md.
constexpr Reference kNetlib[] = {
    {"afiro", "-464.7531429", true},     {"sc50a", "-64.57507706", true},     {"sc50b", "-70", true},
    {"sc105", "-52.20206121", true},     {"adlittle", "225494.9632", true},   {"blend", "-30.81214985", true},
    {"kb2", "-1749.90013", true},        {"recipe", "-266.616", true},        {"share2b", "-415.7322407", true},
    {"stocfor1", "-41131.97622", true},  {"scagr7", "-2331389.824", true},    {"boeing2", "-315.018728", true},
    {"israel", "-896644.8219", true},    {"brandy", "1518.509896", true},
};
constexpr Reference kMiplib[] = {
    {"flugpl", "1201500", true}, {"p0033", "3089", true},     {"enigma", "0", false},
    {"lseu", "1120", false},     {"stein27", "18", true},     {"mod008", "307", true},
    {"egout", "568.1007", false}, {"vpm1", "20", false},      {"vpm2", "13.75", false},
    {"gt2", "21166", false},     {"bell5", "8966406.49152", false}, {"bell3a", "878430.316", false},
    {"p0201", "7615", true},     {"misc03", "3360", true},    {"rgn", "82.1999", true},
    {"pp08a", "7350", false},    {"pk1", "11", false},        {"markshare1", "1", false},
};

eta::sim::HostProblem g_problem;
eta::sim::HostWorkspace g_workspace;

std::string data_dir() { return ETA_SHARED_DATA_DIR; }

eta::milp::Result<double> solve_file(const std::string& path, std::uint32_t node_limit) {
  eta::sim::HostMilp model;
  const std::string err = eta::sim::read_mps_file(path, model);
  INFO(err);
  REQUIRE(err.empty());
  auto p = g_problem.view();
  REQUIRE(eta::sim::load(model, p) == eta::Status::Ok);
  eta::milp::Settings<double> s;
  s.max_nodes = node_limit;
  return eta::milp::solve(p, g_workspace.view(), s);
}

double value(const Reference& r) { return std::strtod(r.optimum, nullptr); }

/// 1e-6 relative, or one unit of the reference's last printed digit (printed optima are cut).
double tolerance(const Reference& r) {
  const std::string s = r.optimum;
  const auto dot = s.find('.');
  const double printed = dot == std::string::npos ? 1.0 : std::pow(10.0, -static_cast<double>(s.size() - dot - 1));
  return std::max(1e-6 * std::max(1.0, std::fabs(value(r))), printed);
}

}  // namespace

TEST_SUITE("public_instances") {
  TEST_CASE("the public test data is present") {
    INFO("expected the public instances in the checkout: " << data_dir());
    CHECK(std::filesystem::exists(data_dir() + "/netlib/afiro.mps"));
    CHECK(std::filesystem::exists(data_dir() + "/miplib3/p0033.mps"));
  }

  TEST_CASE("Netlib LPs reach their reference optima") {
    for (const Reference& ref : kNetlib) {
      const std::string name = ref.file;
      CAPTURE(name);
      const auto r = solve_file(data_dir() + "/netlib/" + name + ".mps", 1);
      CHECK(r.status == eta::milp::MilpStatus::Optimal);
      CHECK(std::fabs(r.objective - value(ref)) <= tolerance(ref));
    }
  }

  TEST_CASE("MIPLIB 3: optimal when proven, honest when stopped by the node limit") {
    int proven = 0;
    for (const Reference& ref : kMiplib) {
      const std::string name = ref.file;
      CAPTURE(name);
      const auto r = solve_file(data_dir() + "/miplib3/" + name + ".mps", 12000);
      MESSAGE(name << ": " << std::string(eta::milp::to_string(r.status)) << " objective " << r.objective << " bound "
                       << r.best_bound << " nodes " << r.nodes);
      const double tol = tolerance(ref);
      const double optimum = value(ref);
      if (r.status == eta::milp::MilpStatus::Optimal) {
        ++proven;
        CHECK(std::fabs(r.objective - optimum) <= tol);
      } else {
        CHECK_FALSE(ref.must_be_proven);
        CHECK((r.status == eta::milp::MilpStatus::NodeLimitFeasible ||
               r.status == eta::milp::MilpStatus::NodeLimitNoIncumbent));
        CHECK(r.best_bound <= optimum + tol);
        if (r.has_incumbent()) CHECK(r.objective >= optimum - tol);
      }
      CHECK(r.best_bound <= r.objective + tol);
    }
    CHECK(proven >= 8);
  }

  TEST_CASE("markshare1: the node limit returns an honest incumbent") {
    const auto r = solve_file(data_dir() + "/miplib3/markshare1.mps", 3000);
    CHECK(r.status == eta::milp::MilpStatus::NodeLimitFeasible);
    REQUIRE(r.has_incumbent());
    CHECK(r.objective >= 1.0);
    CHECK(r.best_bound <= 1.0);
    CHECK(r.nodes == 3000);
  }
}
