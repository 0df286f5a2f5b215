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
    eta::test::reset_asserts();
    eta::FixedVector<int, 3> v;
    CHECK(v.push_back(1) == eta::Status::Ok);
    CHECK(v.push_back(2) == eta::Status::Ok);
    CHECK(v.push_back(3) == eta::Status::Ok);
    CHECK(v.full());
    CHECK(eta::test::assert_count() == 0);
    CHECK(v.push_back(4) == eta::Status::Full);
    CHECK(v.size() == 3);
    CHECK(v[2] == 3);
    CHECK(eta::test::last_assert().code == eta::ErrorCode::ContainerFull);
    CHECK(eta::test::assert_count() == 1);
  }

  TEST_CASE("fixed vector index out of range is reported and clamped into storage") {
    eta::test::reset_asserts();
    eta::FixedVector<int, 4> v;
    (void)v.push_back(7);
    (void)v.push_back(9);
    CHECK(v[5] == 9);
    CHECK(eta::test::last_assert().code == eta::ErrorCode::IndexOutOfRange);
  }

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
    CHECK(vb.resize(9) == eta::Status::Full);
    CHECK(vb.resize(2) == eta::Status::Ok);
    CHECK(b.size() == 2);
    eta::FixedVector<int, 1> e;
    eta::test::reset_asserts();
    CHECK(e.pop_back() == eta::Status::Empty);
    CHECK(eta::test::last_assert().code == eta::ErrorCode::ContainerEmpty);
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
      (void)v.push_back(i);
    }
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
