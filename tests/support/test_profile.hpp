// The test profile: every check on, and an assert handler that records instead of halting.
//
// Any eta assert that fires inside a test case fails that case ("unexpected eta assert" with the
// code and the file:line of the check), on the host and on every MCU suite. A test that provokes
// one on purpose says so with an ExpectAsserts scope and checks what it recorded:
//   eta::test::ExpectAsserts expect;
//   CHECK(v.push_back(4) == eta::Status::Full);
//   CHECK(expect.count() == 1);
//   CHECK(expect.last().code == eta::ErrorCode::ContainerFull);
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "eta/assert.hpp"

namespace eta::test {

/// The last failed check and how many there were since reset_asserts() (expected or not).
AssertInfo last_assert() noexcept;
std::size_t assert_count() noexcept;
void reset_asserts() noexcept;
/// Asserts that fired outside any ExpectAsserts scope since the test binary started.
std::size_t unexpected_assert_count() noexcept;

/// While one is alive, asserts are recorded but do not fail the test case. Not nestable across
/// test cases: each test case starts with no scope open (a REQUIRE that ends a case early
/// cannot leave one open for the next).
class ExpectAsserts {
 public:
  ExpectAsserts() noexcept;
  ~ExpectAsserts();
  ExpectAsserts(const ExpectAsserts&) = delete;
  ExpectAsserts& operator=(const ExpectAsserts&) = delete;
  /// Asserts recorded since this scope opened.
  std::size_t count() const noexcept { return assert_count() - start_; }
  AssertInfo last() const noexcept { return last_assert(); }

 private:
  std::size_t start_;
};

/// Heap calls made so far by anything linked into the test binary (host builds; 0 elsewhere).
/// Compare two readings around library calls: the difference must be 0.
std::uint64_t heap_calls() noexcept;
/// True when heap_calls() really counts (false on targets without the allocation guard).
bool heap_counting_enabled() noexcept;

/// Equal C strings (the names from to_string(); no std::string: some targets have no C++ library).
inline bool same_text(const char* a, const char* b) noexcept { return std::strcmp(a, b) == 0; }

}  // namespace eta::test
