// The new-ground term: the explored grid's ages, the value of a disc of ground, and the
// frontiers chosen from them (model/frontier.hpp), and how the evaluator counts them.
#include <doctest/doctest.h>

#include "eta/model/evaluator.hpp"
#include "eta/model/explored.hpp"
#include "eta/model/frontier.hpp"

using eta::model::Disc;
using eta::model::Frontier;
using eta::model::Point;
using eta::model::Rect;

namespace {
using T = float;
using Grid = eta::model::ExploredGrid<T, 32>;
using NoDiscs = eta::Span<const Disc<T>>;

eta::model::World<T> one_robot(Point<T> at, T speed) {
  eta::model::World<T> w;
  w.box = Rect<T>{{0, 0}, {16, 16}};
  w.tau = 2;
  (void)w.robots.push_back(eta::model::Robot<T>{7, at, speed, 1, 4});
  return w;
}
}  // namespace

TEST_SUITE("model") {
  TEST_CASE("explored grid ages: never sensed is the oldest, a mark makes it 0, each period adds one up to the cap") {
    static Grid g;
    auto v = g.view();
    eta::model::grid_reset(v, Rect<T>{{0, 0}, {16, 16}});
    CHECK(eta::model::grid_age_at(v, 3, 4) == eta::model::kMaxCellAge);
    CHECK(eta::model::grid_mark(v, Rect<T>{{0, 0}, {2, 2}}) == eta::model::ExploreResult::Added);  // cells 0..3 per axis
    CHECK(eta::model::grid_age_at(v, 0, 0) == 0);
    CHECK(eta::model::grid_age_at(v, 3, 3) == 0);
    CHECK(eta::model::grid_age_at(v, 4, 3) == eta::model::kMaxCellAge);
    for (int p = 0; p < 3; ++p) eta::model::grid_age(v);
    CHECK(eta::model::grid_age_at(v, 1, 2) == 3);
    CHECK(eta::model::grid_age_at(v, 2, 1) == 3);  // both nibbles of a byte age
    CHECK(eta::model::grid_age_at(v, 9, 9) == eta::model::kMaxCellAge);  // saturated, not wrapped
    (void)eta::model::grid_mark(v, Rect<T>{{1.1f, 0}, {1.4f, 0.4f}});  // cell (2, 0) only (centre 1.25, 0.25): its neighbours keep their age
    CHECK(eta::model::grid_age_at(v, 2, 0) == 0);
    CHECK(eta::model::grid_age_at(v, 1, 0) == 3);
    CHECK(eta::model::grid_age_at(v, 3, 0) == 3);
    for (int p = 0; p < 40; ++p) eta::model::grid_age(v);
    CHECK(eta::model::grid_age_at(v, 2, 0) == eta::model::kMaxCellAge);
    CHECK(eta::model::grid_explored_at(v, Point<T>{1.2f, 0.1f}));  // ages never forget that it was explored
    CHECK(eta::model::grid_age_at(v, 32, 0) == eta::model::kMaxCellAge);  // outside: the oldest
  }

  TEST_CASE("disc gain: ages summed over the cells of the disc, claimed ground and old-free ground worth nothing") {
    static Grid g;
    auto v = g.view();
    CHECK(eta::model::disc_gain(v, Disc<T>{{8, 8}, 2}, NoDiscs()) == 0);  // no grid laid yet
    eta::model::grid_reset(v, Rect<T>{{0, 0}, {16, 16}});
    const T fresh = eta::model::disc_gain(v, Disc<T>{{8, 8}, 2}, NoDiscs());
    // pi r^2 / cell area = 4 pi / 0.25 = 50.3 cells of age 15.
    CHECK(fresh == doctest::Approx(15.0 * 50.3).epsilon(0.12));
    (void)eta::model::grid_mark(v, Rect<T>{{6, 6}, {10, 10}});
    CHECK(eta::model::disc_gain(v, Disc<T>{{8, 8}, 2}, NoDiscs()) == 0);  // all just sensed
    eta::model::grid_age(v);
    eta::model::grid_age(v);
    const T two = eta::model::disc_gain(v, Disc<T>{{8, 8}, 2}, NoDiscs());
    CHECK(two == doctest::Approx(fresh * 2 / 15).epsilon(0.01));  // revisits are worth their age
    const Disc<T> claim[] = {{{8, 8}, 3}};
    CHECK(eta::model::disc_gain(v, Disc<T>{{8, 8}, 2}, NoDiscs(claim)) == 0);
    // Half of a disc at the box's edge lies outside the box: about half the gain.
    eta::model::grid_reset(v, Rect<T>{{0, 0}, {16, 16}});
    CHECK(eta::model::disc_gain(v, Disc<T>{{0, 8}, 2}, NoDiscs()) == doctest::Approx(fresh / 2).epsilon(0.15));
  }

  TEST_CASE("frontiers: towards unexplored ground, two disjoint squares per robot, claimed in id order") {
    static Grid g;
    auto v = g.view();
    eta::model::grid_reset(v, Rect<T>{{0, 0}, {16, 16}});
    (void)eta::model::grid_mark(v, Rect<T>{{0, 0}, {8, 16}});  // the west half is explored
    eta::model::World<T> w = one_robot({7, 8}, 1);               // b = 2 m
    Frontier<T> out[eta::model::kFrontiersPerRobot * eta::kMaxRobots];
    const eta::model::FrontierSettings fs;
    std::size_t n = eta::model::choose_frontiers(v, eta::model::view(w), NoDiscs(), fs, out, 32);
    REQUIRE(n == 2);
    CHECK(out[0].robot == 0);
    CHECK(out[0].pos.x == doctest::Approx(9));  // east, a whole budget
    CHECK(out[0].pos.y == doctest::Approx(8));
    CHECK(out[0].half == doctest::Approx(0.3f));
    CHECK(out[0].value >= out[1].value);
    CHECK(out[1].pos.x > 7);  // the second best also heads east
    for (std::size_t q = 0; q < n; ++q) (void)w.frontiers.push_back(out[q]);
    CHECK(eta::model::validate(eta::model::view(w)) == eta::model::WorldStatus::Ok);  // disjoint, valued, in the box
    // The evaluator: E gains the value of the square robot 0 ends in.
    const Point<T> at[] = {out[0].pos};
    const auto s = eta::model::evaluate(eta::model::view(w), eta::Span<const Point<T>>(at), eta::model::lexicographic_weights(1, 0, 15));
    CHECK(s.new_ground == out[0].value);
    CHECK(s.explore == out[0].value);
    const Point<T> home[] = {{7, 8}};
    CHECK(eta::model::evaluate(eta::model::view(w), eta::Span<const Point<T>>(home), eta::model::Weights{1, 1, 1, 1}).new_ground == 0);
    CHECK(eta::model::frontier_most(eta::model::view(w)) == out[0].value);
    // Fully explored and just sensed: nothing is worth going for.
    (void)eta::model::grid_mark(v, Rect<T>{{0, 0}, {16, 16}});
    CHECK(eta::model::choose_frontiers(v, eta::model::view(one_robot({7, 8}, 1)), NoDiscs(), fs, out, 32) == 0);
    // Two robots side by side in the explored half: the lower id takes the best ground, and the
    // other one's best square is elsewhere (its disc would overlap the claim).
    eta::model::grid_reset(v, Rect<T>{{0, 0}, {16, 16}});
    (void)eta::model::grid_mark(v, Rect<T>{{0, 0}, {8, 16}});
    eta::model::World<T> two = one_robot({7, 8}, 1);
    (void)two.robots.push_back(eta::model::Robot<T>{3, {7, 8.5f}, 1, 1, 4});  // id 3 < 7: served first
    n = eta::model::choose_frontiers(v, eta::model::view(two), NoDiscs(), fs, out, 32);
    REQUIRE(n == 4);
    CHECK(out[0].robot == 1);
    CHECK(out[2].robot == 0);
    const T dx = out[0].pos.x - out[2].pos.x, dy = out[0].pos.y - out[2].pos.y;
    CHECK(dx * dx + dy * dy > T(1));
    // A robot that cannot move claims its disc and gets no frontier.
    two.robots[1].speed = 0;
    n = eta::model::choose_frontiers(v, eta::model::view(two), NoDiscs(), fs, out, 32);
    for (std::size_t q = 0; q < n; ++q) CHECK(out[q].robot == 0);
    // The output bound holds, and a peer's claim changes the choice.
    CHECK(eta::model::choose_frontiers(v, eta::model::view(two), NoDiscs(), fs, out, 1) == 1);
    const Disc<T> east[] = {{{9, 8}, 1}};
    n = eta::model::choose_frontiers(v, eta::model::view(one_robot({7, 8}, 1)), NoDiscs(east), fs, out, 32);
    REQUIRE(n >= 1);
    CHECK((out[0].pos.x != doctest::Approx(9) || out[0].pos.y != doctest::Approx(8)));
    // An obstacle over the best point: not chosen.
    eta::model::World<T> blocked = one_robot({7, 8}, 1);
    (void)blocked.obstacles.push_back(Rect<T>{{8.5f, 7.5f}, {9.5f, 8.5f}});
    n = eta::model::choose_frontiers(v, eta::model::view(blocked), NoDiscs(), fs, out, 32);
    for (std::size_t q = 0; q < n; ++q) CHECK(!blocked.obstacles[0].contains(out[q].pos));
  }
}
