#include <doctest/doctest.h>

#include "../support/test_profile.hpp"
#include "eta/detail/eigen.hpp"

TEST_SUITE("eigen") {
  TEST_CASE("eigen_assert is routed to eta's handler") {
    eta::test::ExpectAsserts expect;
    Eigen::Matrix<float, 2, 2> m = Eigen::Matrix<float, 2, 2>::Identity();
    const volatile int good_rows = 2;
    auto ok_block = m.block(0, 0, good_rows, 1);
    CHECK(ok_block(1, 0) == doctest::Approx(0.0f));
    CHECK(expect.count() == 0);
    const volatile int bad_rows = 3;
    auto bad_block = m.block(0, 0, bad_rows, 1);  // Eigen checks the range in the constructor
    (void)bad_block;                              // never read
    CHECK(expect.count() >= 1);
    CHECK(expect.last().code == eta::ErrorCode::EigenAssert);
  }

  TEST_CASE("fixed-size Eigen arithmetic does not allocate") {
    const auto before = eta::test::heap_calls();
    eta::Vec2T<double> a(3.0, 4.0);
    eta::Vec2T<double> b = a * 2.0;
    const double n = b.norm();
    CHECK(eta::test::heap_calls() == before);
    CHECK(n == doctest::Approx(10.0));
  }
}
