// The sparse basis factorization's fixed pool: a factorization that does not fit is a
// capacity verdict (never an overflow), a pool that holds the LU but few updates re-factorizes
// more often and gives the same answers, and the LU of a dense kernel solves exactly.
#include <doctest/doctest.h>

#include <cmath>

#include "../../support/milp_fixture.hpp"
#include "../../support/test_profile.hpp"

using eta::milp::Entry;
using eta::milp::MilpStatus;
using eta::test::MilpFixture;

namespace {
constexpr std::size_t kN = 8;

/// A x = b with a dense, diagonally dominant A (unique solution x*, all 8 columns basic) and
/// x in [-100, 100]; objective sum x. @return the residual check's right-hand side b.
template <typename T>
void dense_system(eta::milp::ProblemView<T> p, double a[kN][kN], double b[kN]) {
  eta::test::SplitMix64 rng{7};
  p.clear();
  for (std::size_t j = 0; j < kN; ++j) (void)p.add_col(-100, 100, 1);
  for (std::size_t i = 0; i < kN; ++i) {
    Entry<T> row[kN];
    b[i] = rng.range(-20, 20);
    for (std::size_t j = 0; j < kN; ++j) {
      a[i][j] = i == j ? 20.0 + rng.range(0, 5) : rng.range(1, 4);
      row[j] = Entry<T>{static_cast<eta::milp::Index>(j), static_cast<T>(a[i][j])};
    }
    (void)p.add_row(eta::Span<const Entry<T>>(row, kN), static_cast<T>(b[i]), static_cast<T>(b[i]));
  }
}
}  // namespace

TEST_SUITE("milp") {
  TEST_CASE_TEMPLATE("basis factor: an LU that does not fit the pool is capacity_exceeded", T, float, double) {
    static eta::milp::Problem<T, kN, kN, kN * kN> problem;
    static eta::milp::Workspace<T, kN, kN, kN * kN, 16, kN> tiny;            // pool: 8 entries
    static eta::milp::Workspace<T, kN, kN, kN * kN, 16, 4 * kN * kN> roomy;  // pool: 256 entries
    double a[kN][kN], b[kN];
    dense_system<T>(problem.view(), a, b);
    const auto before = eta::test::heap_calls();
    const auto small = eta::milp::solve(problem.view(), tiny.view(), eta::milp::Settings<T>{});
    CHECK(eta::test::heap_calls() == before);
    CHECK(small.status == MilpStatus::CapacityExceeded);
    CHECK_FALSE(small.has_incumbent());
    CHECK(small.factor_nnz_max <= kN);  // the pool's peak never passes its capacity

    const auto big = eta::milp::solve(problem.view(), roomy.view(), eta::milp::Settings<T>{});
    REQUIRE(big.status == MilpStatus::Optimal);
    CHECK(big.factor_nnz_max > kN);  // the dense kernel's LU needed more than the tiny pool
    const double tol = sizeof(T) >= 8 ? 1e-9 : 1e-3;
    for (std::size_t i = 0; i < kN; ++i) {
      double act = 0;
      for (std::size_t j = 0; j < kN; ++j) act += a[i][j] * static_cast<double>(big.x[j]);
      CHECK(std::fabs(act - b[i]) <= tol * 20);
    }
  }

  TEST_CASE_TEMPLATE("basis factor: a pool with little room for updates gives the same answers", T, float, double) {
    // The fixture's default pool against one that fits the LU and about one update: more
    // factorizations, same statuses and optima on 100 random local-shaped MILPs.
    using Fx = MilpFixture<T>;
    static eta::milp::Workspace<T, Fx::kRows, Fx::kCols, Fx::kNnz, Fx::kNodes, 2 * Fx::kRows> narrow;
    eta::sim::RandomMilpShape shape;
    shape.max_rows = 30;
    shape.max_cont = 12;
    shape.max_bin = 24;
    std::uint32_t more_factorizations = 0, compared = 0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      auto p = Fx::fresh();
      if (eta::sim::random_milp<T>(seed, shape, p) != eta::Status::Ok) continue;
      CAPTURE(seed);
      const auto wide = Fx::solve();
      const auto tight = eta::milp::solve(Fx::problem().view(), narrow.view(), eta::milp::Settings<T>{});
      CHECK(tight.factor_nnz_max <= 2 * Fx::kRows);
      if (tight.status == MilpStatus::CapacityExceeded) continue;  // an LU larger than 80 entries
      ++compared;
      CHECK(tight.status == wide.status);
      if (wide.status == MilpStatus::Optimal && tight.status == MilpStatus::Optimal) {
        const double scale = 1.0 + std::fabs(static_cast<double>(wide.objective));
        CHECK(std::fabs(static_cast<double>(tight.objective - wide.objective)) <= (sizeof(T) >= 8 ? 1e-6 : 1e-2) * scale);
      }
      if (tight.refactorizations > wide.refactorizations) ++more_factorizations;
    }
    CHECK(compared >= 80);
    CHECK(more_factorizations >= 10);  // the narrow pool really did re-factorize more
  }
}
