// The test profile: every check on, and an assert handler that records instead of halting.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "eta/assert.hpp"

namespace eta::test {

/// The last failed check and how many there were since reset_asserts().
AssertInfo last_assert() noexcept;
std::size_t assert_count() noexcept;
void reset_asserts() noexcept;

/// Heap calls made so far by anything linked into the test binary (host builds; 0 elsewhere).
/// Compare two readings around library calls: the difference must be 0.
std::uint64_t heap_calls() noexcept;
/// True when heap_calls() really counts (false on targets without the allocation guard).
bool heap_counting_enabled() noexcept;

/// Equal C strings (the names from to_string(); no std::string: some targets have no C++ library).
inline bool same_text(const char* a, const char* b) noexcept { return std::strcmp(a, b) == 0; }

}  // namespace eta::test
