#include <doctest/doctest.h>

#include "eta/model/cgo.hpp"

using eta::model::Point;
using eta::model::Rect;

namespace {
eta::milp::Problem<double, 160, 160, 2048> g_problem;
eta::milp::Workspace<double, 160, 160, 2048, 4096> g_workspace;
eta::model::PathWorkspace<double> g_paths;
}  // namespace

TEST_SUITE("model") {
  TEST_CASE("CGO: groups by the link graph, one MILP per group, verified positions") {
    eta::model::World<double> w;
    w.box = Rect<double>{{0, 0}, {12, 12}};
    w.tau = 2;
    // Group A: robots 0, 1, 2 chained (0-1 and 1-2 within 3, 0-2 not); group B: robots 3, 4.
    (void)w.robots.push_back({0, {0, 0}, 1, 1, 3});
    (void)w.robots.push_back({1, {2.5, 0}, 1, 1, 3});
    (void)w.robots.push_back({2, {5, 0}, 1, 1, 3});
    (void)w.robots.push_back({3, {10, 10}, 1, 1, 3});
    (void)w.robots.push_back({4, {11, 10}, 1, 1, 3});
    (void)w.targets.push_back({0, {1, 2}, 1});
    (void)w.targets.push_back({1, {10, 8.5}, 2});
    (void)w.obstacles.push_back(Rect<double>{{7, 2}, {9, 6}});
    const auto wv = eta::model::view(w);
    std::uint8_t group[eta::kMaxRobots];
    REQUIRE(eta::model::communication_groups(wv, group) == 2);
    CHECK(group[0] == 0);
    CHECK(group[1] == 0);
    CHECK(group[2] == 0);
    CHECK(group[3] == 1);
    CHECK(group[4] == 1);
    for (std::uint8_t g = 0; g < 2; ++g) {
      eta::model::World<double> gw;
      eta::model::group_world(wv, group, g, gw);
      CHECK(gw.robots.size() == (g == 0 ? 3u : 2u));
      Point<double> plan[eta::kMaxRobots];
      eta::milp::Settings<double> s;
      s.max_nodes = 5000;
      const auto gv = eta::model::view(gw);
      auto pv = g_problem.view();
      const auto r = eta::model::solve_group(gv, pv, g_workspace.view(), s, g_paths, plan);
      CAPTURE(g);
      REQUIRE(r.build == eta::Status::Ok);
      CHECK(r.status == eta::milp::MilpStatus::Optimal);
      CHECK(r.stats.binaries < r.stats.binaries_naive);
      // The claimed score holds in exact geometry, and every position is reachable.
      const auto weights = eta::model::lexicographic_weights(gw.robots.size(), gw.explored.size());
      const auto exact = eta::model::evaluate(gv, eta::Span<const Point<double>>(plan, gw.robots.size()), weights);
      CHECK(static_cast<double>(exact.weighted) >= r.objective - 1e-6);
      for (std::size_t i = 0; i < gw.robots.size(); ++i) {
        CHECK(eta::model::reachable(gw.robots[i].pos, plan[i], gw.robots[i].speed * gw.tau, gw.box, gv.obstacles, g_paths));
      }
      // Each group covers its target (group B needs both robots on target 1).
      CHECK(exact.covered >= 1);
    }
  }
}
