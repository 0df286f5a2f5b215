// doctest_lite's own test (host): passing and failing assertions of every kind, so that the
// harness of the rv32imac suite is shown to report failures, go on after a CHECK and end a test
// case at a REQUIRE. ctest eta.doctest_lite.reports_failures checks the summary and the messages.
#include <doctest/doctest.h>

namespace {
bool g_after_require = false;
}

TEST_SUITE("doctest_lite") {
  TEST_CASE("passing checks of every kind") {
    const int three = 3;
    const float third = 1.0f / 3.0f;
    CAPTURE(three);
    CHECK(three == 3);
    CHECK(three != 4);
    CHECK(three < 4);
    CHECK_FALSE(three > 4);
    CHECK(third == doctest::Approx(0.3333333));
    CHECK(0.5 != doctest::Approx(0.51).epsilon(0.001));
    REQUIRE(true);
    MESSAGE("a message " << three << " " << third);
  }

  TEST_CASE("a failing check reports its values and the test goes on") {
    const int one = 1, two = 2;
    CAPTURE(two);
    CHECK(one == two);   // fails: "1 == 2", logged two := 2
    CHECK(one + 1 == two);  // passes: the case goes on
  }

  TEST_CASE("a failing require ends the test case") {
    REQUIRE_FALSE(true);
    g_after_require = true;
  }

  TEST_CASE("nothing ran after the require") { CHECK_FALSE(g_after_require); }

  TEST_CASE("ADD_FAIL_CHECK_AT fails the case at the given place and the case goes on") {
    CHECK(doctest::is_running_in_test);
    ADD_FAIL_CHECK_AT("lib/somewhere.hpp", 42, "unexpected eta assert: " << "container_full");
    g_after_require = false;
  }

  TEST_CASE_TEMPLATE("a template case runs once per type", T, float, double) {
    CHECK(static_cast<T>(0.5) + static_cast<T>(0.25) == doctest::Approx(0.75));
  }
}

int main(int argc, char** argv) {
  doctest::Context context;
  context.applyCommandLine(argc, argv);
  return context.run();
}
