// Negative test of the link-time heap proof: this image allocates, so its link must fail with
// an undefined reference to __wrap_malloc. Built only by the ctest case eta.m4.no_heap_negative.
#include <cstdlib>

void* volatile g_keep;  // volatile global: GCC may not elide the malloc/free pair

int main() {
  g_keep = std::malloc(16);
  std::free(g_keep);
  return 0;
}
