#include <doctest/doctest.h>

#include <limits>

#include "../../support/test_profile.hpp"
#include "eta/model/explored.hpp"
#include "eta/model/world.hpp"

using eta::model::Rect;
using eta::model::WorldStatus;

namespace {
template <typename T>
eta::model::World<T> paper_like() {
  eta::model::World<T> w;
  w.box = Rect<T>{{0, 0}, {12, 12}};
  w.tau = 4;
  (void)w.obstacles.push_back(Rect<T>{{0, 4}, {5, 6}});
  (void)w.obstacles.push_back(Rect<T>{{4, 8}, {8, 10}});
  (void)w.robots.push_back(eta::model::Robot<T>{0, {0, 0}, T(1.5), T(1.5), 4});
  (void)w.robots.push_back(eta::model::Robot<T>{1, {1, 0}, 2, 1, 4});
  (void)w.targets.push_back(eta::model::Target<T>{0, {3, 3}, 1});
  (void)w.explored.push_back(Rect<T>{{0, 0}, {1, 1}});
  return w;
}
}  // namespace

TEST_SUITE("model") {
  TEST_CASE_TEMPLATE("world validation: every defect has its own status", T, float, double) {
    CHECK(validate(view(paper_like<T>())) == WorldStatus::Ok);
    const T nan = std::numeric_limits<T>::quiet_NaN();
    auto w = paper_like<T>();
    w.robots[0].pos.x = nan;
    CHECK(validate(view(w)) == WorldStatus::NotFinite);
    w = paper_like<T>();
    w.targets[0].pos.y = std::numeric_limits<T>::infinity();
    CHECK(validate(view(w)) == WorldStatus::NotFinite);
    w = paper_like<T>();
    w.box.hi.x = -1;
    CHECK(validate(view(w)) == WorldStatus::BadBox);
    w = paper_like<T>();
    w.tau = 0;
    CHECK(validate(view(w)) == WorldStatus::BadPeriod);
    w = paper_like<T>();
    w.robots[1].sensing = -1;
    CHECK(validate(view(w)) == WorldStatus::NegativeRange);
    w = paper_like<T>();
    w.robots[1].speed = -1;
    CHECK(validate(view(w)) == WorldStatus::NegativeRange);
    w = paper_like<T>();
    w.obstacles[0].hi.x = w.obstacles[0].lo.x;
    CHECK(validate(view(w)) == WorldStatus::BadObstacle);
    w = paper_like<T>();
    w.explored[0].hi.y = -3;
    CHECK(validate(view(w)) == WorldStatus::BadExplored);
    w = paper_like<T>();
    w.targets[0].required = 0;
    CHECK(validate(view(w)) == WorldStatus::BadRequirement);
    w = paper_like<T>();
    w.robots[0].pos = {13, 0};
    CHECK(validate(view(w)) == WorldStatus::OutsideBox);
    w = paper_like<T>();
    w.targets[0].pos = {-1, 0};
    CHECK(validate(view(w)) == WorldStatus::OutsideBox);
    w = paper_like<T>();
    w.robots[0].pos = {2, 5};
    CHECK(validate(view(w)) == WorldStatus::InsideObstacle);
    w.robots[0].pos = {5, 5};  // on the boundary: free space
    CHECK(validate(view(w)) == WorldStatus::Ok);
    w = paper_like<T>();
    w.robots[1].id = 0;
    CHECK(validate(view(w)) == WorldStatus::DuplicateId);
    w = paper_like<T>();
    (void)w.targets.push_back(eta::model::Target<T>{0, {1, 1}, 2});
    CHECK(validate(view(w)) == WorldStatus::DuplicateId);
    w = paper_like<T>();  // new ground: of a robot, in the box, a square, a value in 1..15, disjoint per robot
    (void)w.frontiers.push_back(eta::model::Frontier<T>{{3, 1}, T(0.5), 0, 4});
    (void)w.frontiers.push_back(eta::model::Frontier<T>{{3.5f, 1}, T(0.5), 1, 4});  // overlaps robot 0's: fine
    CHECK(validate(view(w)) == WorldStatus::Ok);
    w.frontiers[1].robot = 2;
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers[1].robot = 0;  // robot 0's squares overlap
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers[1] = eta::model::Frontier<T>{{5, 1}, T(0.5), 0, 16};
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers[1].value = 0;
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers[1].value = 15;
    CHECK(validate(view(w)) == WorldStatus::Ok);
    w.frontiers[1].half = 0;
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers[1].half = T(0.5);
    w.frontiers[1].pos.x = 13;
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers[1].pos.x = 5;
    CHECK(validate(view(w)) == WorldStatus::Ok);
    // A robot holds kFrontiersPerRobot disjoint squares at most.
    for (std::size_t k = w.frontiers.size(); k <= eta::model::kFrontiersPerRobot; ++k) {
      (void)w.frontiers.push_back(eta::model::Frontier<T>{{static_cast<T>(1 + 2 * k), 8}, T(0.5), 0, 4});
    }
    CHECK(validate(view(w)) == WorldStatus::BadFrontier);
    w.frontiers.back().robot = 1;
    CHECK(validate(view(w)) == WorldStatus::Ok);
    w.frontiers[1].pos.x = nan;
    CHECK(validate(view(w)) == WorldStatus::NotFinite);
    for (int i = 0; i < static_cast<int>(WorldStatus::kCount); ++i) {
      CHECK_FALSE(eta::test::same_text(to_string(static_cast<WorldStatus>(i)), "unknown"));
    }
  }

  TEST_CASE("explored rectangles: covered, merged, evicted, dropped") {
    eta::FixedVector<Rect<float>, 3> set;
    using eta::model::ExploreResult;
    CHECK(add_explored(set.view(), Rect<float>{{0, 0}, {1, 1}}) == ExploreResult::Added);
    CHECK(add_explored(set.view(), Rect<float>{{0.2f, 0.2f}, {0.8f, 0.8f}}) == ExploreResult::Covered);
    CHECK(add_explored(set.view(), Rect<float>{{1, 0}, {2, 1}}) == ExploreResult::Added);  // merges
    REQUIRE(set.size() == 1);
    CHECK(set[0].hi.x == 2.0f);
    CHECK(add_explored(set.view(), Rect<float>{{0, 1}, {2, 3}}) == ExploreResult::Added);  // merges again
    REQUIRE(set.size() == 1);
    CHECK(set[0].area() == doctest::Approx(6.0f));
    CHECK(add_explored(set.view(), Rect<float>{{5, 5}, {6, 6}}) == ExploreResult::Added);
    CHECK(add_explored(set.view(), Rect<float>{{8, 8}, {8.5f, 8.5f}}) == ExploreResult::Added);
    CHECK(set.full());
    CHECK(add_explored(set.view(), Rect<float>{{9, 0}, {9.1f, 0.1f}}) == ExploreResult::Dropped);
    CHECK(add_explored(set.view(), Rect<float>{{9, 0}, {11, 2}}) == ExploreResult::Evicted);
    CHECK(set.size() == 3);
    float total = 0;
    for (const auto& r : set) total += r.area();
    CHECK(total == doctest::Approx(6.0f + 1.0f + 4.0f));  // the 0.25 m^2 piece went
    CHECK(add_explored(set.view(), Rect<float>{{4, 4}, {7, 7}}) == ExploreResult::Added);  // swallows one
    CHECK(set.size() == 3);
    CHECK(add_explored(set.view(), Rect<float>{{1, 1}, {1, 2}}) == ExploreResult::Invalid);
  }

  TEST_CASE_TEMPLATE("explored grid: cells by their centres, never full, Invalid without a box", T, float, double) {
    using eta::model::ExploreResult;
    eta::model::ExploredGrid<T, 10> g;  // 1 m cells over [0, 10]^2
    CHECK_FALSE(g.laid());
    CHECK(grid_mark(g.view(), Rect<T>{{0, 0}, {1, 1}}) == ExploreResult::Invalid);
    grid_reset(g.view(), Rect<T>{{0, 0}, {10, 10}});
    REQUIRE(g.laid());
    CHECK(g.cell_area() == doctest::Approx(1.0));
    // x centres 0.5, 1.5, 2.5 lie in [0.4, 2.6]; y centre 0.5 in [0, 1]
    CHECK(grid_mark(g.view(), Rect<T>{{T(0.4), 0}, {T(2.6), 1}}) == ExploreResult::Added);
    CHECK(g.explored_cells() == 3);
    CHECK(grid_mark(g.view(), Rect<T>{{T(0.5), T(0.2)}, {T(1.5), T(0.8)}}) == ExploreResult::Covered);
    CHECK(grid_mark(g.view(), Rect<T>{{T(0.6), T(0.6)}, {T(1.4), T(1.4)}}) == ExploreResult::Covered);  // no centre
    CHECK(grid_mark(g.view(), Rect<T>{{2, 2}, {1, 3}}) == ExploreResult::Invalid);
    CHECK(grid_mark(g.view(), Rect<T>{{0, 0}, {std::numeric_limits<T>::quiet_NaN(), 3}}) == ExploreResult::Invalid);
    CHECK(grid_mark(g.view(), Rect<T>{{-50, -50}, {50, 50}}) == ExploreResult::Added);  // clipped to the box
    CHECK(g.explored_cells() == 100);
    // Far more squares than the rectangle set holds: every one is kept.
    grid_reset(g.view(), Rect<T>{{0, 0}, {10, 10}});
    for (int k = 0; k < 50; ++k) {
      const T x = static_cast<T>(k % 10), y = static_cast<T>((k / 10) * 2);
      CHECK(grid_mark(g.view(), Rect<T>{{x + T(0.1), y + T(0.1)}, {x + T(0.9), y + T(0.9)}}) == ExploreResult::Added);
    }
    CHECK(g.explored_cells() == 50);
    grid_reset(g.view(), Rect<T>{{0, 0}, {0, 10}});  // an empty box: no grid
    CHECK_FALSE(g.laid());
  }

  TEST_CASE_TEMPLATE("explored grid: extraction is the largest explored rectangles in the window, disjoint", T, float, double) {
    constexpr std::size_t N = 12;
    eta::model::ExploredGrid<T, N> g;
    std::uint32_t seed = 12345;
    const auto next = [&seed] {
      seed = seed * 1664525u + 1013904223u;
      return seed >> 8;
    };
    for (int trial = 0; trial < 60; ++trial) {
      grid_reset(g.view(), Rect<T>{{0, 0}, {T(N), T(N)}});  // 1 m cells
      bool on[N][N] = {};
      for (int k = 0; k < 6; ++k) {  // a few explored blocks
        const std::size_t x0 = next() % N, y0 = next() % N, w = 1 + next() % 6, h = 1 + next() % 6;
        (void)grid_mark(g.view(), Rect<T>{{T(x0) + T(0.3), T(y0) + T(0.3)}, {T(x0 + w) - T(0.3), T(y0 + h) - T(0.3)}});
        for (std::size_t y = y0; y < y0 + h && y < N; ++y) {
          for (std::size_t x = x0; x < x0 + w && x < N; ++x) on[y][x] = true;
        }
      }
      const std::size_t wx0 = next() % N, wy0 = next() % N;
      const std::size_t wx1 = wx0 + 1 + next() % (N - wx0), wy1 = wy0 + 1 + next() % (N - wy0);
      const Rect<T> window{{T(wx0) + T(0.2), T(wy0) + T(0.2)}, {T(wx1) - T(0.2), T(wy1) - T(0.2)}};  // cells [w0, w1)
      Rect<T> out[3];
      const std::size_t got = grid_extract(g.view(), window, 3, out);
      bool used[N][N] = {};
      for (std::size_t q = 0; q < got; ++q) {
        // the largest rectangle of explored, unused cells of the window (brute force)
        std::size_t best = 0;
        for (std::size_t y0 = wy0; y0 < wy1; ++y0) {
          for (std::size_t x0 = wx0; x0 < wx1; ++x0) {
            for (std::size_t y1 = y0 + 1; y1 <= wy1; ++y1) {
              for (std::size_t x1 = x0 + 1; x1 <= wx1; ++x1) {
                bool all = true;
                for (std::size_t y = y0; y < y1 && all; ++y) {
                  for (std::size_t x = x0; x < x1 && all; ++x) all = on[y][x] && !used[y][x];
                }
                if (all) best = best > (x1 - x0) * (y1 - y0) ? best : (x1 - x0) * (y1 - y0);
              }
            }
          }
        }
        const Rect<T>& r = out[q];
        CAPTURE(trial);
        CAPTURE(q);
        CHECK(static_cast<std::size_t>(r.area() + T(0.5)) == best);
        for (std::size_t y = static_cast<std::size_t>(r.lo.y + T(0.5)); y < static_cast<std::size_t>(r.hi.y + T(0.5)); ++y) {
          for (std::size_t x = static_cast<std::size_t>(r.lo.x + T(0.5)); x < static_cast<std::size_t>(r.hi.x + T(0.5)); ++x) {
            CHECK(on[y][x]);
            CHECK_FALSE(used[y][x]);
            CHECK((x >= wx0 && x < wx1 && y >= wy0 && y < wy1));
            used[y][x] = true;
          }
        }
      }
      if (got < 3) {  // it stopped because nothing explored and unused is left in the window
        for (std::size_t y = wy0; y < wy1; ++y) {
          for (std::size_t x = wx0; x < wx1; ++x) CHECK_FALSE((on[y][x] && !used[y][x]));
        }
      }
    }
    Rect<T>* none = nullptr;
    CHECK(grid_extract(g.view(), Rect<T>{{0, 0}, {T(N), T(N)}}, 0, none) == 0);
  }
}
