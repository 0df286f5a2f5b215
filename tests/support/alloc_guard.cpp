// Host-only allocation counter: replaces global operator new/delete and wraps malloc/calloc/
// realloc (-Wl,--wrap=...) so that tests can prove lib/ never touches the heap.
#include <cstdlib>
#include <new>

#include "test_profile.hpp"

namespace {
std::uint64_t g_heap_calls = 0;
}

extern "C" {
void* __real_malloc(std::size_t n);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t n);
void* __wrap_malloc(std::size_t n) {
  ++g_heap_calls;
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  ++g_heap_calls;
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t n) {
  ++g_heap_calls;
  return __real_realloc(p, n);
}
}

void* operator new(std::size_t n) {
  ++g_heap_calls;
  if (void* p = __real_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_heap_calls;
  return __real_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace eta::test {
std::uint64_t heap_calls() noexcept { return g_heap_calls; }
bool heap_counting_enabled() noexcept { return true; }
}  // namespace eta::test
