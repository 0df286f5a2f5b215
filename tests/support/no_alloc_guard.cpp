// Targets without the host allocation guard (the Cortex-M4 image proves "no heap" at link time).
#include "test_profile.hpp"

namespace eta::test {
std::uint64_t heap_calls() noexcept { return 0; }
bool heap_counting_enabled() noexcept { return false; }
}  // namespace eta::test
