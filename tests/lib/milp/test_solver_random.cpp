// Random small pure-integer programs checked against brute-force enumeration, float and double,
// with pseudocost branching and with reliability (strong) branching.
#include <doctest/doctest.h>

#include <cmath>

#include "../../support/milp_fixture.hpp"
#include "../../support/test_profile.hpp"

using eta::milp::ColType;
using eta::milp::Entry;
using eta::milp::MilpStatus;
using eta::test::MilpFixture;

namespace {

struct Instance {
  int n, m;
  int lb[6], ub[6], cost[6];
  int a[5][6];
  int lo[5], hi[5];  // -1000 / 1000 mean infinite
  bool maximize;
};

Instance random_instance(eta::test::SplitMix64& rng) {
  Instance in{};
  in.n = rng.range(2, 6);
  in.m = rng.range(1, 5);
  in.maximize = rng.range(0, 1) == 1;
  for (int j = 0; j < in.n; ++j) {
    in.lb[j] = rng.range(-2, 1);
    in.ub[j] = in.lb[j] + rng.range(0, 3);
    in.cost[j] = rng.range(-6, 6);
  }
  for (int i = 0; i < in.m; ++i) {
    int act_lo = 0, act_hi = 0;
    for (int j = 0; j < in.n; ++j) {
      in.a[i][j] = rng.range(0, 2) == 0 ? 0 : rng.range(-5, 5);
      const int p = in.a[i][j] * in.lb[j], q = in.a[i][j] * in.ub[j];
      act_lo += p < q ? p : q;
      act_hi += p < q ? q : p;
    }
    const int kind = rng.range(0, 3);  // <=, >=, =, ranged
    const int mid = rng.range(act_lo, act_hi);
    in.lo[i] = kind == 0 ? -1000 : (kind == 3 ? mid - rng.range(0, 3) : mid);
    in.hi[i] = kind == 1 ? 1000 : (kind == 3 ? mid + rng.range(0, 3) : mid);
    if (kind == 0) in.hi[i] = mid;
  }
  return in;
}

/// Brute force: returns false if infeasible, else the optimum in *best.
bool enumerate(const Instance& in, long* best) {
  int x[6];
  for (int j = 0; j < in.n; ++j) x[j] = in.lb[j];
  bool found = false;
  for (;;) {
    bool ok = true;
    for (int i = 0; i < in.m && ok; ++i) {
      int act = 0;
      for (int j = 0; j < in.n; ++j) act += in.a[i][j] * x[j];
      ok = (in.lo[i] == -1000 || act >= in.lo[i]) && (in.hi[i] == 1000 || act <= in.hi[i]);
    }
    if (ok) {
      long z = 0;
      for (int j = 0; j < in.n; ++j) z += static_cast<long>(in.cost[j]) * x[j];
      if (!found || (in.maximize ? z > *best : z < *best)) *best = z;
      found = true;
    }
    int j = 0;
    while (j < in.n && ++x[j] > in.ub[j]) {
      x[j] = in.lb[j];
      ++j;
    }
    if (j == in.n) break;
  }
  return found;
}

template <typename T>
void build(const Instance& in) {
  auto p = MilpFixture<T>::fresh();
  for (int j = 0; j < in.n; ++j) {
    (void)p.add_col(static_cast<T>(in.lb[j]), static_cast<T>(in.ub[j]), static_cast<T>(in.cost[j]),
                    ColType::Integer);
  }
  for (int i = 0; i < in.m; ++i) {
    Entry<T> row[6];
    for (int j = 0; j < in.n; ++j) row[j] = Entry<T>{static_cast<eta::milp::Index>(j), static_cast<T>(in.a[i][j])};
    const T lo = in.lo[i] == -1000 ? -eta::milp::infinity<T>() : static_cast<T>(in.lo[i]);
    const T hi = in.hi[i] == 1000 ? eta::milp::infinity<T>() : static_cast<T>(in.hi[i]);
    (void)p.add_row(eta::Span<const Entry<T>>(row, static_cast<std::size_t>(in.n)), lo, hi);
  }
  p.set_sense(in.maximize ? eta::milp::Sense::Maximize : eta::milp::Sense::Minimize);
}

}  // namespace

TEST_SUITE("milp") {
  TEST_CASE_TEMPLATE("random integer programs agree with brute force", T, float, double) {
    // Branching rules: pseudocosts; reliability branching (full trial LPs); reliability
    // branching with one-pivot trials (capped bounds) over every candidate; pseudocosts after a
    // feasibility pump at the root; node propagation with propagating dives; root probing.
    eta::milp::Settings<T> rules[6];
    for (auto& r : rules) r.extensions = eta::milp::extended_search<T>();
    rules[1].reliability = 4;
    rules[2].reliability = 255;
    rules[2].strong_candidates = 16;
    rules[2].strong_lookahead = 32;
    rules[2].strong_pivots = 1;
    rules[3].pump_rounds = 20;
    rules[3].use_rounding_heuristic = false;  // the pump rounds and checks every LP point itself
    rules[4].node_propagation = true;
    rules[4].dive_period = 3;
    rules[5].probing_rounds = 3;
    for (int rule = 0; rule < 6; ++rule) {
      CAPTURE(rule);
      eta::test::SplitMix64 rng{sizeof(T) * 1000003u};
      int feasible = 0, infeasible = 0;
      std::uint32_t strong_lps = 0, strong_closed = 0, pump_lps = 0, pump_incumbents = 0;
      std::uint32_t pruned = 0, dive_lps = 0, cuts_or_fixed = 0;
      std::uint64_t heap_during_solves = 0;
      for (int trial = 0; trial < 300; ++trial) {
        const Instance in = random_instance(rng);
        long best = 0;
        const bool has = enumerate(in, &best);
        build<T>(in);
        const auto h0 = eta::test::heap_calls();
        const auto rows = MilpFixture<T>::problem().view().rows();
        const auto nnz = MilpFixture<T>::problem().view().nnz();
        const auto r = MilpFixture<T>::solve(rules[rule]);
        CHECK(MilpFixture<T>::problem().view().rows() == rows);  // probing's rows removed again
        CHECK(MilpFixture<T>::problem().view().nnz() == nnz);
        pruned += r.propagation_pruned;
        dive_lps += r.dive_lps;
        cuts_or_fixed += r.cuts + r.probing_fixed;
        heap_during_solves += eta::test::heap_calls() - h0;
        strong_lps += r.strong_lps;
        strong_closed += r.strong_closed;
        pump_lps += r.pump_lps;
        pump_incumbents += r.pump_incumbents;
        CAPTURE(trial);
        if (!has) {
          ++infeasible;
          CHECK(r.status == MilpStatus::Infeasible);
          continue;
        }
        ++feasible;
        REQUIRE(r.status == MilpStatus::Optimal);
        CHECK(static_cast<double>(r.objective) == doctest::Approx(static_cast<double>(best)).epsilon(1e-6));
        for (int j = 0; j < in.n; ++j) {
          const double v = static_cast<double>(r.x[j]);
          CHECK(v == std::round(v));
          CHECK(v >= in.lb[j]);
          CHECK(v <= in.ub[j]);
        }
      }
      CHECK(heap_during_solves == 0);
      CHECK(feasible > 100);
      CHECK(infeasible > 10);
      if (rule == 4) {  // propagation pruned nodes before their LP; the dives ran
        CHECK(pruned > 10);
        CHECK(dive_lps > 100);
      } else if (rule == 5) {  // probing fixed columns, tightened bounds or added rows
        CHECK(cuts_or_fixed > 10);
      } else if (rule == 3) {  // the pump ran where the root had no incumbent, and found some
        CHECK(strong_lps == 0);
        CHECK(pump_lps > 50);
        CHECK(pump_incumbents > 10);
      } else if (rule == 0) {
        CHECK(strong_lps == 0);
        CHECK(pump_lps == 0);
      } else if (rule < 3) {  // the trials ran, and some closed a child
        CHECK(strong_lps > 100);
        CHECK(strong_closed > 10);
      }
    }
  }
}
