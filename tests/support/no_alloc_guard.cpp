// Targets without the host allocation guard (the MCU images prove "no heap" at link time).
#include "test_profile.hpp"

#if defined(__riscv)
// No C++ library is linked on rv32imac (see cmake/riscv64-unknown-elf-rv32imac.cmake): the test
// image's own global operator new/delete, on picolibc's malloc, for the one test that allocates.
#include <cstdlib>
#include <new>
void* operator new(std::size_t n) {
  void* p = std::malloc(n != 0 ? n : 1);
  if (p == nullptr) std::abort();
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace eta::test {
std::uint64_t heap_calls() noexcept { return 0; }
bool heap_counting_enabled() noexcept { return false; }
}  // namespace eta::test
