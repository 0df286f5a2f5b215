#include <doctest/doctest.h>

#include "../support/test_profile.hpp"
#include "eta/containers/fixed_vector.hpp"
#include "eta/status.hpp"


namespace {
// Algorithms take the capacity-erased view: one function serves every capacity.
int sum(eta::VectorView<const int> v) {
  int s = 0;
  for (int x : v) s += x;
  return s;
}
}  // namespace

TEST_SUITE("containers") {
  TEST_CASE("fixed vector pushes up to capacity, then reports Full") {
    eta::test::ExpectAsserts expect;  // push_back on a full vector is a caller's bug: reported
    eta::FixedVector<int, 3> v;
    CHECK(v.push_back(1) == eta::Status::Ok);
    CHECK(v.push_back(2) == eta::Status::Ok);
    CHECK(v.push_back(3) == eta::Status::Ok);
    CHECK(v.full());
    CHECK(expect.count() == 0);
    CHECK(v.push_back(4) == eta::Status::Full);
    CHECK(v.size() == 3);
    CHECK(v[2] == 3);
    CHECK(expect.last().code == eta::ErrorCode::ContainerFull);
    CHECK(expect.count() == 1);
  }

  TEST_CASE("try_push_back on a full vector is an expected outcome: Full, no assert") {
    eta::FixedVector<int, 2> v;
    CHECK(v.try_push_back(1) == eta::Status::Ok);
    CHECK(v.view().try_push_back(2) == eta::Status::Ok);
    CHECK(v.try_push_back(3) == eta::Status::Full);
    CHECK(v.view().try_push_back(4) == eta::Status::Full);
    CHECK(v.size() == 2);
    CHECK(v[0] == 1);
    CHECK(v[1] == 2);
    CHECK(eta::test::unexpected_assert_count() == 0);  // and the test main would fail this case
  }

  TEST_CASE("fixed vector index out of range is reported and clamped into storage") {
    eta::test::ExpectAsserts expect;
    eta::FixedVector<int, 4> v;
    (void)v.push_back(7);
    (void)v.push_back(9);
    CHECK(v[5] == 9);
    CHECK(expect.count() == 1);
    CHECK(expect.last().code == eta::ErrorCode::IndexOutOfRange);
  }

#ifndef DOCTEST_LITE  // doctest_lite has no should_fail(); its selftest checks ADD_FAIL_CHECK_AT
  // The test profile itself: an assert that no ExpectAsserts scope expects fails the case (this
  // one is marked should_fail, so it passes only if the handler failed it).
  TEST_CASE("an eta assert that the case did not expect fails it" * doctest::should_fail()) {
    eta::FixedVector<int, 1> v;
    (void)v.push_back(1);
    (void)v.push_back(2);  // full: the handler records it and fails this case
    CHECK(v.size() == 1);
  }
#endif

  TEST_CASE("views of different capacities share one algorithm") {
    eta::FixedVector<int, 2> a;
    eta::FixedVector<int, 8> b;
    (void)a.push_back(1);
    (void)a.push_back(2);
    for (int i = 0; i < 8; ++i) (void)b.push_back(i);
    const auto& ca = a;
    const auto& cb = b;
    CHECK(sum(ca.view()) == 3);
    CHECK(sum(cb.view()) == 28);
    auto vb = b.view();
    CHECK(vb.capacity() == 8);
    CHECK(vb.erase(0) == eta::Status::Ok);
    CHECK(b.size() == 7);
    CHECK(b[0] == 1);
    CHECK(vb.pop_back() == eta::Status::Ok);
    CHECK(b.back() == 6);
    {
      eta::test::ExpectAsserts expect;
      CHECK(vb.resize(9) == eta::Status::Full);
      CHECK(expect.count() == 1);
    }
    CHECK(vb.resize(2) == eta::Status::Ok);
    CHECK(b.size() == 2);
    eta::FixedVector<int, 1> e;
    eta::test::ExpectAsserts expect;
    CHECK(e.pop_back() == eta::Status::Empty);
    CHECK(expect.count() == 1);
    CHECK(expect.last().code == eta::ErrorCode::ContainerEmpty);
  }

  TEST_CASE("every status and error code has a distinct name") {
    for (int i = 0; i < static_cast<int>(eta::Status::kCount); ++i) {
      const char* a = eta::to_string(static_cast<eta::Status>(-i));
      CHECK_FALSE(eta::test::same_text(a, "unknown"));
      for (int j = 0; j < i; ++j) CHECK_FALSE(eta::test::same_text(a, eta::to_string(static_cast<eta::Status>(-j))));
    }
    CHECK(eta::test::same_text(eta::to_string(static_cast<eta::Status>(-100)), "unknown"));
    for (int i = 0; i < static_cast<int>(eta::ErrorCode::kCount); ++i) {
      CHECK_FALSE(eta::test::same_text(eta::to_string(static_cast<eta::ErrorCode>(i)), "unknown"));
    }
  }

  TEST_CASE("containers never touch the heap") {
    const auto before = eta::test::heap_calls();
    eta::FixedVector<double, 16> v;
    for (int i = 0; i < 20; ++i) {
      (void)v.try_push_back(i);  // 4 past capacity: Full, no assert
    }
    CHECK(v.size() == 16);
    const auto after = eta::test::heap_calls();
    CHECK(after == before);
  }

  TEST_CASE("the allocation guard sees a heap allocation") {
    if (!eta::test::heap_counting_enabled()) return;
    const auto before = eta::test::heap_calls();
    auto* volatile p = new int(3);
    const auto after = eta::test::heap_calls();
    delete p;
    CHECK(after == before + 1);
  }
}
