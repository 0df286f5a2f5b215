// The test binaries' main: doctest (or doctest_lite on targets without a C++ library) with eta's
// test assert handler, which records every failed check and fails the running test case unless
// the case opened an ExpectAsserts scope (test_profile.hpp).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>

#include "test_profile.hpp"

namespace eta::test {
namespace {
AssertInfo g_last{ErrorCode::None, "", 0};
std::size_t g_count = 0;
std::size_t g_unexpected = 0;
int g_expect_depth = 0;

void record(const AssertInfo& info) {
  g_last = info;
  ++g_count;
  if (g_expect_depth > 0) return;
  ++g_unexpected;
  if (doctest::is_running_in_test) {
    char text[64];
    std::snprintf(text, sizeof text, "unexpected eta assert: %s", to_string(info.code));
    ADD_FAIL_CHECK_AT(info.file, info.line, text);
  }
}
}  // namespace

AssertInfo last_assert() noexcept { return g_last; }
std::size_t assert_count() noexcept { return g_count; }
std::size_t unexpected_assert_count() noexcept { return g_unexpected; }
void reset_asserts() noexcept {
  g_last = AssertInfo{ErrorCode::None, "", 0};
  g_count = 0;
}
ExpectAsserts::ExpectAsserts() noexcept : start_(g_count) { ++g_expect_depth; }
ExpectAsserts::~ExpectAsserts() {
  if (g_expect_depth > 0) --g_expect_depth;
}
/// Every test case starts with no ExpectAsserts scope open.
void start_test_case() noexcept { g_expect_depth = 0; }
}  // namespace eta::test

#ifdef DOCTEST_LITE
#else
namespace {
struct CaseStart : doctest::IReporter {
  explicit CaseStart(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_start(const doctest::TestCaseData&) override { eta::test::start_test_case(); }
  void test_case_reenter(const doctest::TestCaseData&) override { eta::test::start_test_case(); }
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};
REGISTER_LISTENER("eta_case_start", 1, CaseStart);
}  // namespace
#endif

int main(int argc, char** argv) {
  eta::set_assert_handler(&eta::test::record);
#ifdef DOCTEST_LITE
  doctest::lite::state().on_case_start = &eta::test::start_test_case;
#endif
  doctest::Context context;
  context.applyCommandLine(argc, argv);
  return context.run();
}
