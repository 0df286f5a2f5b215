#include <doctest/doctest.h>

#include "eta/model/evaluator.hpp"

using eta::model::Point;
using eta::model::Rect;

TEST_SUITE("model") {
  TEST_CASE_TEMPLATE("evaluator: coverage, connectivity, spread and exploration by hand", T, float, double) {
    eta::model::World<T> w;
    w.box = Rect<T>{{0, 0}, {12, 12}};
    w.tau = 4;
    // Three robots: sensing 1, communication 4 (robot 2: 2, so its links are shorter).
    (void)w.robots.push_back({0, {0, 0}, 1, 1, 4});
    (void)w.robots.push_back({1, {0, 0}, 1, 1, 4});
    (void)w.robots.push_back({2, {0, 0}, 1, 1, 2});
    (void)w.targets.push_back({0, {1, 0}, 1});  // needs one robot
    (void)w.targets.push_back({1, {5, 0}, 2});  // needs two
    (void)w.explored.push_back(Rect<T>{{0, 0}, {2, 2}});
    const eta::model::Weights wt = eta::model::lexicographic_weights(3, 1);
    CHECK(wt.delta == 1);
    CHECK(wt.gamma == 4);       // 3 robots x 1 rectangle + 1
    CHECK(wt.beta == 4 * 4);    // 3 pairs + 1
    CHECK(wt.alpha == 16 * 4);
    // Robot 0 at (1,0) covers target 0; robots 1 and 2 at (5,0.5) and (5.5,-0.5) cover target 1.
    const Point<T> pos[] = {{1, 0}, {5, T(0.5)}, {T(5.5), T(-0.5)}};
    const auto s = eta::model::evaluate(view(w), eta::Span<const Point<T>>(pos, 3), wt);
    CHECK(s.covered == 2);
    CHECK(s.covers[0][0] == 1u);
    CHECK(s.covers[1][0] == 2u);
    CHECK(s.covers[2][0] == 2u);
    CHECK(s.senses(0, 0));
    CHECK_FALSE(s.senses(0, 1));
    CHECK(s.senses(2, 1));
    // Links: 0-1 distance 4.03 > 4: no; 1-2 distance 1.12 <= 2: yes; 0-2 4.53: no. One pair.
    CHECK(s.connected == 1);
    // Apart (>= 2): 0-1 yes, 0-2 yes, 1-2 no.
    CHECK(s.apart == 2);
    // Outside the interior of [0,2]^2: robots 1 and 2, and robot 0 on its side y = 0.
    CHECK(s.explore == 3);
    CHECK(s.weighted == 2 * wt.alpha + 1 * wt.beta + 2 * wt.gamma + 3 * wt.delta);
    // Move robot 0 to (2.5,0): the chain 0-1-2 closes (0-1 distance 2.55 <= 4), but target 0
    // (distance 1.5 > 1) is lost.
    const Point<T> pos2[] = {{T(2.5), 0}, {5, T(0.5)}, {T(5.5), T(-0.5)}};
    const auto s2 = eta::model::evaluate(view(w), eta::Span<const Point<T>>(pos2, 3), wt);
    CHECK(s2.covered == 1);
    CHECK(s2.connected == 3);  // transitive: 0 and 2 talk through 1
    // One more target covered beats every connectivity, spread and exploration gain.
    CHECK(s.weighted > s2.weighted);
    // E of the first robots only (World::explorers), and never past the positions given.
    w.explorers = 1;
    CHECK(eta::model::evaluate(view(w), eta::Span<const Point<T>>(pos, 3), wt).explore == 1);  // robot 0, on the side
    w.explorers = 0;
    CHECK(eta::model::evaluate(view(w), eta::Span<const Point<T>>(pos, 2), wt).explore == 2);  // robots 0 and 1 placed
  }
}
