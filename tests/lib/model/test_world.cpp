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
}
