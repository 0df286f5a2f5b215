// Hand-checked LPs and MILPs, statuses and limits, in float and double.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "../../support/milp_fixture.hpp"
#include "../../support/test_profile.hpp"

using eta::milp::ColType;
using eta::milp::Entry;
using eta::milp::MilpStatus;
using eta::milp::Sense;
using eta::test::MilpFixture;

namespace {
template <typename T>
constexpr T inf() {
  return eta::milp::infinity<T>();
}
template <typename T>
double tol() {
  return sizeof(T) >= 8 ? 1e-7 : 1e-3;
}
}  // namespace

namespace {
/// Six binary items, value 3 + i and weight 2 + i, maximised with lo <= total weight <= hi.
template <typename T>
void knapsack6(T lo, T hi) {
  auto p = MilpFixture<T>::fresh();
  Entry<T> row[6];
  for (int i = 0; i < 6; ++i) {
    const auto j = p.add_col(0, 1, static_cast<T>(3 + i), ColType::Binary);
    row[i] = Entry<T>{j, static_cast<T>(2 + i)};
  }
  (void)p.add_row(row, lo, hi);
  p.set_sense(Sense::Maximize);
}
}  // namespace

TEST_SUITE("milp") {
  TEST_CASE_TEMPLATE("LP: textbook maximisation", T, float, double) {
    // max 3x + 5y  s.t.  x <= 4, 2y <= 12, 3x + 2y <= 18, x, y >= 0  ->  x = 2, y = 6, z = 36
    auto p = MilpFixture<T>::fresh();
    const auto x = p.add_col(0, inf<T>(), 3);
    const auto y = p.add_col(0, inf<T>(), 5);
    const Entry<T> r0[] = {{x, 1}};
    const Entry<T> r1[] = {{y, 2}};
    const Entry<T> r2[] = {{x, 3}, {y, 2}};
    (void)p.add_row(r0, -inf<T>(), 4);
    (void)p.add_row(r1, -inf<T>(), 12);
    (void)p.add_row(r2, -inf<T>(), 18);
    p.set_sense(Sense::Maximize);
    const auto before = eta::test::heap_calls();
    const auto r = MilpFixture<T>::solve();
    CHECK(eta::test::heap_calls() == before);
    REQUIRE(r.status == MilpStatus::Optimal);
    CHECK(static_cast<double>(r.objective) == doctest::Approx(36.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.x[x]) == doctest::Approx(2.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.x[y]) == doctest::Approx(6.0).epsilon(tol<T>()));
    CHECK(r.nodes == 1);
  }

  TEST_CASE_TEMPLATE("LP: equality, ranged rows, free and negative-bounded columns", T, float, double) {
    // min x - y + 2z  s.t.  x + y + z = 4, 1 <= x - y <= 2, z >= -1 (free x, y in [-3, 3])
    // -> x - y = 1 (its least), z = -1 (x + y = 5 <= 3 + 3): x = 3, y = 2, objective 1 - 2 = -1
    auto p = MilpFixture<T>::fresh();
    const auto x = p.add_col(-inf<T>(), inf<T>(), 1);
    const auto y = p.add_col(-3, 3, -1);
    const auto z = p.add_col(-1, inf<T>(), 2);
    const Entry<T> r0[] = {{x, 1}, {y, 1}, {z, 1}};
    const Entry<T> r1[] = {{x, 1}, {y, -1}};
    (void)p.add_row(r0, 4, 4);
    (void)p.add_row(r1, 1, 2);
    const auto r = MilpFixture<T>::solve();
    REQUIRE(r.status == MilpStatus::Optimal);
    CHECK(static_cast<double>(r.objective) == doctest::Approx(-1.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.x[z]) == doctest::Approx(-1.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.x[x]) == doctest::Approx(3.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.x[y]) == doctest::Approx(2.0).epsilon(tol<T>()));
  }

  TEST_CASE_TEMPLATE("LP: infeasible and unbounded are told apart", T, float, double) {
    auto p = MilpFixture<T>::fresh();
    const auto x = p.add_col(0, inf<T>(), 1);
    const auto y = p.add_col(0, inf<T>(), 1);
    const Entry<T> r0[] = {{x, 1}, {y, 1}};
    (void)p.add_row(r0, -inf<T>(), 1);
    (void)p.add_row(r0, 2, inf<T>());
    CHECK(MilpFixture<T>::solve().status == MilpStatus::Infeasible);

    auto q = MilpFixture<T>::fresh();
    const auto a = q.add_col(0, inf<T>(), -1);
    const auto b = q.add_col(0, inf<T>(), 0);
    const Entry<T> s0[] = {{a, 1}, {b, -1}};
    (void)q.add_row(s0, -inf<T>(), 1);
    const auto r = MilpFixture<T>::solve();
    CHECK(r.status == MilpStatus::Unbounded);
    CHECK_FALSE(r.has_incumbent());
  }

  TEST_CASE_TEMPLATE("MILP: small knapsack", T, float, double) {
    // max 8a + 11b + 6c + 4d  s.t.  5a + 7b + 4c + 3d <= 14, binary  ->  b, c, d: 21
    auto p = MilpFixture<T>::fresh();
    const T value[] = {8, 11, 6, 4};
    const T weight[] = {5, 7, 4, 3};
    Entry<T> row[4];
    for (int i = 0; i < 4; ++i) {
      const auto j = p.add_col(0, 1, value[i], ColType::Binary);
      row[i] = Entry<T>{j, weight[i]};
    }
    (void)p.add_row(row, -inf<T>(), 14);
    p.set_sense(Sense::Maximize);
    const auto r = MilpFixture<T>::solve();
    REQUIRE(r.status == MilpStatus::Optimal);
    CHECK(static_cast<double>(r.objective) == doctest::Approx(21.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.best_bound) == doctest::Approx(21.0).epsilon(tol<T>()));
    CHECK(static_cast<double>(r.x[0]) == doctest::Approx(0.0));
    CHECK(static_cast<double>(r.x[1]) == doctest::Approx(1.0));
  }

  TEST_CASE_TEMPLATE("MILP: general integers with an offset", T, float, double) {
    // max x + y + 10  s.t.  2x + 3y <= 12, 2x + y <= 6.5, integer in [0, 10] -> 4 + 10 (e.g. 1,3 / 2,2)
    auto p = MilpFixture<T>::fresh();
    const auto x = p.add_col(0, 10, 1, ColType::Integer);
    const auto y = p.add_col(0, 10, 1, ColType::Integer);
    const Entry<T> r0[] = {{x, 2}, {y, 3}};
    const Entry<T> r1[] = {{x, 2}, {y, 1}};
    (void)p.add_row(r0, -inf<T>(), 12);
    (void)p.add_row(r1, -inf<T>(), T(6.5));
    p.set_sense(Sense::Maximize);
    p.set_objective_offset(10);
    const auto r = MilpFixture<T>::solve();
    REQUIRE(r.status == MilpStatus::Optimal);
    CHECK(static_cast<double>(r.objective) == doctest::Approx(14.0).epsilon(tol<T>()));
    CHECK(std::fabs(static_cast<double>(r.x[x]) - std::round(static_cast<double>(r.x[x]))) < 1e-9);
  }

  TEST_CASE_TEMPLATE("MILP: integer infeasible although the LP is feasible", T, float, double) {
    // 2x = 1 with x integer
    auto p = MilpFixture<T>::fresh();
    const auto x = p.add_col(0, 5, 0, ColType::Integer);
    const Entry<T> r0[] = {{x, 2}};
    (void)p.add_row(r0, 1, 1);
    const auto r = MilpFixture<T>::solve();
    CHECK(r.status == MilpStatus::Infeasible);
    CHECK(r.nodes >= 2);
  }

  TEST_CASE_TEMPLATE("a start incumbent is used, and a bad one ignored", T, float, double) {
    knapsack6<T>(-inf<T>(), 10);  // the LP optimum takes a fifth of item 3
    eta::milp::Settings<T> s;
    s.max_nodes = 1;  // only the root: the answer must come from the start point
    s.use_rounding_heuristic = false;
    s.dive_period = 0;
    const T start[6] = {1, 0, 0, 0, 0, 0};  // weight 2, value 3
    s.initial_solution = start;
    const auto r = MilpFixture<T>::solve(s);
    REQUIRE(r.has_incumbent());
    CHECK(r.status == MilpStatus::NodeLimitFeasible);
    CHECK(static_cast<double>(r.objective) >= 3.0 - 1e-6);
    CHECK(static_cast<double>(r.best_bound) >= static_cast<double>(r.objective));
    const T bad[6] = {1, 1, 1, 1, 1, 1};  // over the capacity
    s.initial_solution = bad;
    const auto r2 = MilpFixture<T>::solve(s);
    CHECK(r2.status == MilpStatus::NodeLimitNoIncumbent);
    CHECK_FALSE(r2.has_incumbent());
  }

  TEST_CASE_TEMPLATE("the root dive finds an incumbent that rounding and the root alone do not", T, float, double) {
    knapsack6<T>(9, 10);  // 9 <= weight <= 10: each column locked both ways
    eta::milp::Settings<T> s;
    s.max_nodes = 1;
    s.use_rounding_heuristic = false;
    s.dive_period = 0;
    const auto none = MilpFixture<T>::solve(s);
    CHECK(none.status == MilpStatus::NodeLimitNoIncumbent);
    CHECK(none.dives == 0);
    s.dive_period = 10;
    const auto r = MilpFixture<T>::solve(s);
    REQUIRE(r.has_incumbent());
    CHECK(r.status == MilpStatus::NodeLimitFeasible);
    CHECK(r.dives >= 1);  // the root dive (the incumbent improvement may dive too)
    CHECK(r.dive_lps >= 1);
    CHECK(r.dive_incumbents >= 1);
    CHECK(r.nodes == 1);  // dive LPs are not nodes
    // The dive's point is feasible: weight within the capacity, values integral.
    double weight = 0;
    for (int i = 0; i < 6; ++i) {
      const double v = static_cast<double>(r.x[i]);
      CHECK((v == doctest::Approx(0.0) || v == doctest::Approx(1.0)));
      weight += v * (2 + i);
    }
    CHECK(weight <= 10.0 + 1e-6);
    CHECK(weight >= 9.0 - 1e-6);
  }

  TEST_CASE_TEMPLATE("incumbent improvement: one column moved, its row neighbours freed, finds a better point", T, float, double) {
    knapsack6<T>(-inf<T>(), 10);
    eta::milp::Settings<T> s;
    s.max_nodes = 1;
    s.use_rounding_heuristic = false;
    s.dive_period = 0;
    const T start[6] = {1, 0, 0, 0, 0, 0};  // value 3 of the best 12
    s.initial_solution = start;
    s.improve_incumbent = false;
    const auto plain = MilpFixture<T>::solve(s);
    REQUIRE(plain.has_incumbent());
    CHECK(static_cast<double>(plain.objective) == doctest::Approx(3.0));
    CHECK(plain.improvement_lps == 0);
    s.improve_incumbent = true;
    const auto r = MilpFixture<T>::solve(s);
    REQUIRE(r.has_incumbent());
    CHECK(r.improvement_lps >= 1);
    CHECK(r.improvements >= 1);
    CHECK(static_cast<double>(r.objective) > 3.0);
    CHECK(r.nodes == 1);
    double weight = 0;
    for (int i = 0; i < 6; ++i) weight += static_cast<double>(r.x[i]) * (2 + i);
    CHECK(weight <= 10.0 + 1e-6);
  }

  TEST_CASE_TEMPLATE("limits: iterations, nodes, time, gap", T, float, double) {
    // A 12-item knapsack with many optimal-looking nodes.
    auto p = MilpFixture<T>::fresh();
    Entry<T> row[12];
    for (int i = 0; i < 12; ++i) {
      const auto j = p.add_col(0, 1, static_cast<T>(10 + (i * 7) % 11), ColType::Binary);
      row[i] = Entry<T>{j, static_cast<T>(9 + (i * 5) % 13)};
    }
    (void)p.add_row(row, -inf<T>(), 55);
    p.set_sense(Sense::Maximize);
    const auto full = MilpFixture<T>::solve();
    REQUIRE(full.status == MilpStatus::Optimal);

    eta::milp::Settings<T> s;
    s.max_iterations = 1;
    auto r = MilpFixture<T>::solve(s);
    CHECK(r.status == MilpStatus::IterationLimitNoIncumbent);
    CHECK(r.iterations <= 1);

    s = eta::milp::Settings<T>{};
    s.max_nodes = 2;
    r = MilpFixture<T>::solve(s);
    CHECK((r.status == MilpStatus::NodeLimitFeasible || r.status == MilpStatus::NodeLimitNoIncumbent));
    CHECK(r.nodes <= 2);
    CHECK(static_cast<double>(r.best_bound) >= static_cast<double>(full.objective) - 1e-3);
    if (r.has_incumbent()) CHECK(static_cast<double>(r.objective) <= static_cast<double>(full.objective) + 1e-3);

    s = eta::milp::Settings<T>{};
    struct Clock {
      static std::uint64_t now(void* ctx) { return (*static_cast<std::uint64_t*>(ctx))+= 1000; }
    };
    std::uint64_t fake_us = 0;
    s.clock = &Clock::now;
    s.clock_ctx = &fake_us;
    s.time_limit_us = 1500;  // the second reading after the start passes it
    r = MilpFixture<T>::solve(s);
    CHECK((r.status == MilpStatus::TimeLimitFeasible || r.status == MilpStatus::TimeLimitNoIncumbent));

    s = eta::milp::Settings<T>{};
    s.rel_gap = T(0.5);
    r = MilpFixture<T>::solve(s);
    CHECK((r.status == MilpStatus::GapLimit || r.status == MilpStatus::Optimal));
    REQUIRE(r.has_incumbent());
    CHECK(static_cast<double>(r.objective) >= 0.5 * static_cast<double>(full.objective) - 1e-3);
  }

  TEST_CASE_TEMPLATE("bad input gets a status, never a crash", T, float, double) {
    auto p = MilpFixture<T>::fresh();
    CHECK(p.add_col(1, 0, 0) == eta::milp::kNoIndex);  // lb > ub
    CHECK(p.build_status() == eta::Status::InvalidArgument);
    CHECK(MilpFixture<T>::solve().status == MilpStatus::InvalidInput);

    p = MilpFixture<T>::fresh();
    const T nan = std::numeric_limits<T>::quiet_NaN();
    CHECK(p.add_col(0, 1, nan) == eta::milp::kNoIndex);
    CHECK(MilpFixture<T>::solve().status == MilpStatus::InvalidInput);

    p = MilpFixture<T>::fresh();
    const auto x = p.add_col(0, 1, 1);
    const Entry<T> dup[] = {{x, 1}, {x, 2}};
    CHECK(p.add_row(dup, 0, 1) == eta::milp::kNoIndex);
    CHECK(MilpFixture<T>::solve().status == MilpStatus::InvalidInput);

    p = MilpFixture<T>::fresh();
    for (std::size_t i = 0; i <= MilpFixture<T>::kCols; ++i) (void)p.add_col(0, 1, 1);
    CHECK(p.build_status() == eta::Status::CapacityExceeded);
    CHECK(p.cols() == MilpFixture<T>::kCols);
    CHECK(MilpFixture<T>::solve().status == MilpStatus::CapacityExceeded);

    p = MilpFixture<T>::fresh();
    (void)p.add_col(0, 1, 1);
    eta::milp::Settings<T> s;
    s.int_tol = nan;
    CHECK(MilpFixture<T>::solve(s).status == MilpStatus::InvalidInput);
  }

  TEST_CASE_TEMPLATE("an opt-in stage is invalid input without extended_search(), and runs with it", T, float, double) {
    knapsack6<T>(T(5), T(12));
    for (int stage = 0; stage < 4; ++stage) {
      CAPTURE(stage);
      eta::milp::Settings<T> s;
      s.probing_rounds = stage == 0 ? 2u : 0u;
      s.node_propagation = stage == 1;
      s.pump_rounds = stage == 2 ? 3u : 0u;
      s.use_rounding_heuristic = stage != 2;
      s.reliability = stage == 3 ? 4 : 0;
      CHECK(MilpFixture<T>::solve(s).status == MilpStatus::InvalidInput);
      s.extensions = eta::milp::extended_search<T>();
      const auto r = MilpFixture<T>::solve(s);
      CHECK(r.status == MilpStatus::Optimal);
      CHECK(static_cast<double>(r.objective) == doctest::Approx(15.0).epsilon(tol<T>()));  // three items weighing 12
    }
  }

  TEST_CASE("every solver status has a distinct name") {
    for (int i = 0; i < static_cast<int>(MilpStatus::kCount); ++i) {
      const char* a = eta::milp::to_string(static_cast<MilpStatus>(i));
      CHECK_FALSE(eta::test::same_text(a, "unknown"));
      for (int j = 0; j < i; ++j) CHECK_FALSE(eta::test::same_text(a, eta::milp::to_string(static_cast<MilpStatus>(j))));
    }
  }
}
