// Property tests of the conservative encodings: sound (what the MILP claims is true in Euclidean
// geometry), complete where the spec wants it (a configuration that clearly satisfies the
// relation is not lost), and presolve decisions that agree with sampling.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "../../support/milp_fixture.hpp"
#include "eta/model/linearize.hpp"

using eta::milp::Index;
using eta::model::Decided;
using eta::model::PointTerm;
using eta::test::MilpFixture;
using Fixture = MilpFixture<double>;

namespace {
constexpr double kMargin = 1e-5;  // the encodings' safety margin in double (linearize.hpp)

struct Box {
  double x0, x1, y0, y1;
};

double uniform(eta::sim::SplitMix64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng.next() >> 11) / 9007199254740992.0;
}
Box random_box(eta::sim::SplitMix64& rng) {
  const double x = uniform(rng, 0, 8), y = uniform(rng, 0, 8);
  const double w = rng.range(0, 3) == 0 ? 0 : uniform(rng, 0, 3), h = rng.range(0, 3) == 0 ? 0 : uniform(rng, 0, 3);
  return {x, x + w, y, y + h};
}
PointTerm<double> add_point(eta::milp::ProblemView<double>& p, const Box& b, double cx, double cy) {
  PointTerm<double> t;
  t.x = p.add_col(b.x0, b.x1, cx);
  t.y = p.add_col(b.y0, b.y1, cy);
  return t;
}
/// Solves with the indicator fixed to 1 (or maximised when fix is false).
eta::milp::Result<double> solve_with(eta::milp::ProblemView<double>& p, Index indicator, bool fix) {
  if (fix) {
    (void)p.set_col_bounds(indicator, 1, 1);
  } else {
    for (Index j = 0; j < p.cols(); ++j) (void)p.set_cost(j, j == indicator ? 1 : 0);
    p.set_sense(eta::milp::Sense::Maximize);
  }
  return Fixture::solve();
}
}  // namespace

TEST_SUITE("model") {
  TEST_CASE("the polygon table: unit normals, apothem cos(pi/N)") {
    const auto& poly = eta::model::polygon();
    for (std::size_t f = 0; f < eta::kPolygonSides; ++f) {
      CHECK(poly.nx[f] * poly.nx[f] + poly.ny[f] * poly.ny[f] == doctest::Approx(1.0).epsilon(1e-15));
    }
    CHECK(poly.apothem == doctest::Approx(std::cos(3.14159265358979323846 / eta::kPolygonSides)).epsilon(1e-15));
  }

  TEST_CASE("within_excess: the largest facet value minus the apothem, bit for bit as the facet loop") {
    // within_excess() may take a short cut for the octagon's symmetric normals: its value must be
    // the facet loop's, to the bit (the position search and the replays rely on it).
    eta::sim::SplitMix64 rng{29};
    const auto& poly = eta::model::polygon();
    auto check = [&](auto zero) {
      using T = decltype(zero);
      const T margin = static_cast<T>(0.01);  // the relation margin, kRelationMargin (linearize.cpp)
      for (int trial = 0; trial < 20000; ++trial) {
        const double scale = trial % 4 == 0 ? 1e-4 : trial % 4 == 1 ? 1.0 : trial % 4 == 2 ? 30.0 : 1e4;
        eta::model::Point<T> a{static_cast<T>(uniform(rng, -scale, scale)), static_cast<T>(uniform(rng, -scale, scale))};
        eta::model::Point<T> b{static_cast<T>(uniform(rng, -scale, scale)), static_cast<T>(uniform(rng, -scale, scale))};
        if (trial % 7 == 0) b.x = a.x;
        if (trial % 11 == 0) b.y = a.y;
        if (trial % 13 == 0) b = a;
        const T r = static_cast<T>(uniform(rng, 0.5, 20.0));
        const T dx = a.x - b.x, dy = a.y - b.y;
        T most = -std::numeric_limits<T>::infinity();
        for (std::size_t f = 0; f < eta::kPolygonSides; ++f) {
          most = std::max(most, static_cast<T>(poly.nx[f]) * dx + static_cast<T>(poly.ny[f]) * dy);
        }
        const T want = most - static_cast<T>(poly.apothem) * (r - margin);
        const T got = eta::model::within_excess(a, b, r);
        if (got != want) {
          MESSAGE("within_excess differs from the facet loop at trial " << trial << ": " << static_cast<double>(got)
                                                                         << " against " << static_cast<double>(want));
          CHECK(got == want);
          return;
        }
      }
    };
    check(0.0f);
    check(0.0);
    CHECK(eta::model::within_excess(eta::model::Point<float>{0, 0}, eta::model::Point<float>{1, 0}, 0.0005f) ==
          std::numeric_limits<float>::infinity());
  }

  TEST_CASE("within r: sound, complete on the inscribed disc, presolve agrees with sampling") {
    eta::sim::SplitMix64 rng{11};
    int open = 0, always_true = 0, always_false = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Box ba = random_box(rng), bb = random_box(rng);
      const double r = uniform(rng, 0.5, 4);
      const bool constant_b = rng.range(0, 2) == 0;
      const double h = (r - kMargin) * eta::model::polygon().apothem;
      // Sampling: is some pair clearly within (inside the inscribed disc)? Are all within r?
      bool some_inside = false, all_within = true, any_in_polygon = false;
      const double cbx = uniform(rng, bb.x0, bb.x1), cby = uniform(rng, bb.y0, bb.y1);
      for (int s = 0; s < 300; ++s) {
        const double axv = uniform(rng, ba.x0, ba.x1), ayv = uniform(rng, ba.y0, ba.y1);
        const double bxv = constant_b ? cbx : uniform(rng, bb.x0, bb.x1), byv = constant_b ? cby : uniform(rng, bb.y0, bb.y1);
        const double d = std::hypot(axv - bxv, ayv - byv);
        some_inside = some_inside || d < h;
        all_within = all_within && d <= r + 1e-12;
        any_in_polygon = any_in_polygon || d < h;
      }
      auto p = Fixture::fresh();
      const PointTerm<double> a = add_point(p, ba, uniform(rng, -1, 1), uniform(rng, -1, 1));
      PointTerm<double> b;
      if (constant_b) {
        b.constant = {cbx, cby};
      } else {
        b = add_point(p, bb, uniform(rng, -1, 1), uniform(rng, -1, 1));
      }
      const auto enc = eta::model::encode_within(p, a, b, r);
      REQUIRE(p.build_status() == eta::Status::Ok);
      CAPTURE(trial);
      if (enc.decided == Decided::AlwaysFalse) {
        ++always_false;
        CHECK_FALSE(any_in_polygon);
        CHECK(enc.rows == 0);
        continue;
      }
      if (enc.decided == Decided::AlwaysTrue) {
        ++always_true;
        CHECK(all_within);
        CHECK(enc.rows == 0);
        continue;
      }
      ++open;
      CHECK(enc.rows <= eta::kPolygonSides);
      // Soundness: with z = 1 and a random objective pushing a and b apart, still within r.
      const auto r1 = solve_with(p, enc.binary, true);
      if (r1.status == eta::milp::MilpStatus::Optimal) {
        const double bxv = constant_b ? cbx : r1.x[b.x], byv = constant_b ? cby : r1.x[b.y];
        CHECK(std::hypot(r1.x[a.x] - bxv, r1.x[a.y] - byv) <= r * (1 + 1e-9));
      } else {
        CHECK(r1.status == eta::milp::MilpStatus::Infeasible);
        CHECK_FALSE(some_inside);
      }
      // Completeness: a pair inside the inscribed disc exists, so z = 1 is reachable.
      if (some_inside) {
        const auto r2 = solve_with(p, enc.binary, false);
        REQUIRE(r2.status == eta::milp::MilpStatus::Optimal);
        CHECK(r2.objective == doctest::Approx(1.0));
      }
    }
    CHECK(open > 30);
    CHECK(always_false > 30);
    CHECK(always_true > 3);
  }

  TEST_CASE("at least R apart: sound in L-infinity, complete, presolve agrees with sampling") {
    eta::sim::SplitMix64 rng{12};
    int open = 0, decided = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Box ba = random_box(rng), bb = random_box(rng);
      const double dist = uniform(rng, 0.5, 5);
      bool some_apart = false, all_apart = true;
      for (int s = 0; s < 300; ++s) {
        const double dx = uniform(rng, ba.x0, ba.x1) - uniform(rng, bb.x0, bb.x1);
        const double dy = uniform(rng, ba.y0, ba.y1) - uniform(rng, bb.y0, bb.y1);
        const double linf = std::fmax(std::fabs(dx), std::fabs(dy));
        some_apart = some_apart || linf >= dist + kMargin;
        all_apart = all_apart && linf >= dist;
      }
      auto p = Fixture::fresh();
      const auto a = add_point(p, ba, uniform(rng, -1, 1), uniform(rng, -1, 1));
      const auto b = add_point(p, bb, uniform(rng, -1, 1), uniform(rng, -1, 1));
      const auto enc = eta::model::encode_apart(p, a, b, dist);
      REQUIRE(p.build_status() == eta::Status::Ok);
      CAPTURE(trial);
      if (enc.decided == Decided::AlwaysTrue) {
        ++decided;
        CHECK(all_apart);
        continue;
      }
      if (enc.decided == Decided::AlwaysFalse) {
        ++decided;
        CHECK_FALSE(some_apart);
        continue;
      }
      ++open;
      const auto r1 = solve_with(p, enc.binary, true);
      if (r1.status == eta::milp::MilpStatus::Optimal) {
        const double linf = std::fmax(std::fabs(r1.x[a.x] - r1.x[b.x]), std::fabs(r1.x[a.y] - r1.x[b.y]));
        CHECK(linf >= dist - 1e-9);  // and so the Euclidean distance too
      } else {
        CHECK(r1.status == eta::milp::MilpStatus::Infeasible);
        CHECK_FALSE(some_apart);
      }
      if (some_apart) {
        const auto r2 = solve_with(p, enc.binary, false);
        REQUIRE(r2.status == eta::milp::MilpStatus::Optimal);
        CHECK(r2.objective == doctest::Approx(1.0));
      }
    }
    CHECK(open > 50);
    CHECK(decided > 20);
  }

  TEST_CASE("outside a rectangle: indicator and hard constraint") {
    eta::sim::SplitMix64 rng{13};
    int open = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Box ba = random_box(rng);
      const double rx = uniform(rng, 0, 8), ry = uniform(rng, 0, 8);
      const eta::model::Rect<double> rect{{rx, ry}, {rx + uniform(rng, 0.5, 4), ry + uniform(rng, 0.5, 4)}};
      bool some_outside = false, all_outside = true;
      for (int s = 0; s < 300; ++s) {
        const eta::model::Point<double> q{uniform(rng, ba.x0, ba.x1), uniform(rng, ba.y0, ba.y1)};
        const eta::model::Rect<double> grown{{rect.lo.x - kMargin, rect.lo.y - kMargin},
                                             {rect.hi.x + kMargin, rect.hi.y + kMargin}};
        some_outside = some_outside || !grown.interior_contains(q);
        all_outside = all_outside && !rect.interior_contains(q);
      }
      const bool require = rng.range(0, 1) == 1;
      auto p = Fixture::fresh();
      const auto a = add_point(p, ba, uniform(rng, -1, 1), uniform(rng, -1, 1));
      const auto enc = eta::model::encode_outside(p, a, rect, require);
      REQUIRE(p.build_status() == eta::Status::Ok);
      CAPTURE(trial);
      if (enc.decided == Decided::AlwaysFalse) {
        CHECK_FALSE(some_outside);
        continue;
      }
      if (enc.decided == Decided::AlwaysTrue && enc.rows == 0) {
        CHECK(all_outside);
        continue;
      }
      ++open;
      const auto r1 = require ? Fixture::solve() : solve_with(p, enc.binary, true);
      if (r1.status == eta::milp::MilpStatus::Optimal) {
        CHECK_FALSE(rect.interior_contains(eta::model::Point<double>{r1.x[a.x], r1.x[a.y]}));
      } else {
        CHECK(r1.status == eta::milp::MilpStatus::Infeasible);
        CHECK_FALSE(some_outside);
      }
      if (!require && some_outside) {
        const auto r2 = solve_with(p, enc.binary, false);
        REQUIRE(r2.status == eta::milp::MilpStatus::Optimal);
        CHECK(r2.objective == doctest::Approx(1.0));
      }
    }
    CHECK(open > 20);
  }
  TEST_CASE("inside a square (new ground): sound with its margin, complete on the shrunk square, presolve agrees with sampling") {
    eta::sim::SplitMix64 rng{31};
    int open = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Box ba = random_box(rng);
      const double cx = uniform(rng, 0, 10), cy = uniform(rng, 0, 10), h = uniform(rng, 0.2, 2);
      const eta::model::Rect<double> sq{{cx - h, cy - h}, {cx + h, cy + h}};
      const eta::model::Rect<double> in = eta::model::inside_region(sq);
      bool some_in = false, all_in = true;
      for (int s = 0; s < 300; ++s) {
        const eta::model::Point<double> q{uniform(rng, ba.x0, ba.x1), uniform(rng, ba.y0, ba.y1)};
        some_in = some_in || in.contains(q);
        all_in = all_in && sq.contains(q);
      }
      auto p = Fixture::fresh();
      const auto a = add_point(p, ba, uniform(rng, -1, 1), uniform(rng, -1, 1));
      const auto enc = eta::model::encode_inside(p, a, sq);
      REQUIRE(p.build_status() == eta::Status::Ok);
      CAPTURE(trial);
      if (enc.decided == Decided::AlwaysFalse) {
        CHECK_FALSE(some_in);
        continue;
      }
      if (enc.decided == Decided::AlwaysTrue) {
        CHECK(all_in);
        CHECK(enc.rows == 0);
        continue;
      }
      ++open;
      CHECK(enc.binaries == 1);
      CHECK(enc.rows <= eta::model::kInsideSize.rows);
      const auto r1 = solve_with(p, enc.binary, true);  // sound: the indicator at 1 puts the point in the square
      if (r1.status == eta::milp::MilpStatus::Optimal) {
        const eta::model::Point<double> q{r1.x[a.x], r1.x[a.y]};
        CHECK(sq.contains(q));
        CHECK(eta::model::inside_excess(q, sq) <= 1e-9);
      } else {
        CHECK(r1.status == eta::milp::MilpStatus::Infeasible);
        CHECK_FALSE(some_in);
      }
      if (some_in) {  // complete: a point of the shrunk square lets the indicator be 1
        const auto r2 = solve_with(p, enc.binary, false);
        REQUIRE(r2.status == eta::milp::MilpStatus::Optimal);
        CHECK(r2.objective == doctest::Approx(1.0));
      }
    }
    CHECK(open > 20);
  }
}
