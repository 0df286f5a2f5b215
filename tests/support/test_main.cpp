#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "test_profile.hpp"

namespace eta::test {
namespace {
AssertInfo g_last{ErrorCode::None, "", 0};
std::size_t g_count = 0;
void record(const AssertInfo& info) {
  g_last = info;
  ++g_count;
}
}  // namespace
AssertInfo last_assert() noexcept { return g_last; }
std::size_t assert_count() noexcept { return g_count; }
void reset_asserts() noexcept {
  g_last = AssertInfo{ErrorCode::None, "", 0};
  g_count = 0;
}
}  // namespace eta::test

int main(int argc, char** argv) {
  eta::set_assert_handler(&eta::test::record);
  doctest::Context context;
  context.applyCommandLine(argc, argv);
  return context.run();
}
