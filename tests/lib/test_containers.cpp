#include <doctest/doctest.h>

#include "../support/test_profile.hpp"
#include "eta/containers/bitset.hpp"
#include "eta/containers/fixed_vector.hpp"
#include "eta/containers/ring_buffer.hpp"
#include "eta/status.hpp"

#include <string>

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

  TEST_CASE("ring buffer is FIFO, refuses when full and counts drops") {
    eta::RingBuffer<int, 3> r;
    int out = 0;
    CHECK(r.pop(out) == eta::Status::Empty);
    for (int i = 0; i < 3; ++i) CHECK(r.push(i) == eta::Status::Ok);
    CHECK(r.push(99) == eta::Status::Full);
    CHECK(r.drops() == 1);
    CHECK(r.pop(out) == eta::Status::Ok);
    CHECK(out == 0);
    CHECK(r.push(3) == eta::Status::Ok);  // wraps around
    for (int expect = 1; expect <= 3; ++expect) {
      CHECK(r.pop(out) == eta::Status::Ok);
      CHECK(out == expect);
    }
    CHECK(r.empty());
  }

  TEST_CASE("bitset sets, clears, counts and rejects bad indices") {
    eta::test::reset_asserts();
    eta::FixedBitset<40> b;
    b.set(0);
    b.set(33);
    b.set(39);
    CHECK(b.count() == 3);
    CHECK(b.test(33));
    b.reset(33);
    CHECK_FALSE(b.test(33));
    CHECK_FALSE(b.test(40));
    CHECK(eta::test::last_assert().code == eta::ErrorCode::IndexOutOfRange);
    b.clear();
    CHECK_FALSE(b.any());
  }

  TEST_CASE("every status and error code has a distinct name") {
    for (int i = 0; i < static_cast<int>(eta::Status::kCount); ++i) {
      const char* a = eta::to_string(static_cast<eta::Status>(-i));
      CHECK(std::string(a) != "unknown");
      for (int j = 0; j < i; ++j) CHECK(std::string(a) != eta::to_string(static_cast<eta::Status>(-j)));
    }
    CHECK(std::string(eta::to_string(static_cast<eta::Status>(-100))) == "unknown");
    for (int i = 0; i < static_cast<int>(eta::ErrorCode::kCount); ++i) {
      CHECK(std::string(eta::to_string(static_cast<eta::ErrorCode>(i))) != "unknown");
    }
  }

  TEST_CASE("containers never touch the heap") {
    const auto before = eta::test::heap_calls();
    eta::FixedVector<double, 16> v;
    eta::RingBuffer<double, 16> r;
    for (int i = 0; i < 20; ++i) {
      (void)v.push_back(i);
      (void)r.push(i);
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
