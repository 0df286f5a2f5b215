// The one assert family of eta. ETA_ASSERT is always on (also under NDEBUG): a failed check
// calls the replaceable handler; if the handler returns, the checking code returns a safe
// value or status, so a test profile can record failures instead of halting.
//
// Which is which:
// - ETA_ASSERT is for a caller's bug only, a broken contract that no input can cause when the
//   code around it is right: an index past a FixedVector's size, push_back() where the caller
//   sized or checked for room, pop_back() on an empty vector, Eigen's internal checks. On a
//   robot the default handler traps (a HardFault): an assert must never fire in flight.
// - Everything a sensor, a radio, a scenario or a busy world can deliver is an expected outcome
//   and returns a Status (status.hpp) or a counted drop, never an assert: a full store
//   (FixedVector::try_push_back, and the planner's policies in planner::OverflowCounts), a
//   malformed or stale frame (wire::Drop), a MILP over capacity (milp::MilpStatus), NaN or
//   out-of-range values (Status::InvalidArgument). The test main fails every test case in which
//   an assert fired that the case did not expect (tests/support/test_profile.hpp).
#pragma once
#include <cstdint>

namespace eta {

enum class ErrorCode : std::uint8_t {
  None = 0,
  IndexOutOfRange,
  ContainerFull,
  ContainerEmpty,
  EigenAssert,
  kCount
};

const char* to_string(ErrorCode c) noexcept;

struct AssertInfo {
  ErrorCode code;    ///< what was violated
  const char* file;  ///< __FILE__ of the check
  int line;          ///< __LINE__ of the check
};

/// Called on every failed check. The default handler traps (__builtin_trap).
using AssertHandler = void (*)(const AssertInfo& info);

/// Installs a handler (nullptr restores the default) and returns the previous one.
AssertHandler set_assert_handler(AssertHandler handler) noexcept;

/// Reports a failed check to the current handler; returns if the handler returns.
void assert_failed(ErrorCode code, const char* file, int line) noexcept;

}  // namespace eta

/// Evaluates to cond; reports a failure with the given ErrorCode when cond is false.
#define ETA_ASSERT(cond, code) \
  ((cond) ? true : (::eta::assert_failed((code), __FILE__, __LINE__), false))

/// Checks cond; on failure reports it and returns `ret` from the enclosing function.
#define ETA_ASSERT_OR_RETURN(cond, code, ret) \
  do {                                         \
    if (!ETA_ASSERT(cond, code)) return ret;   \
  } while (false)
