#include "eta/assert.hpp"

namespace eta {
namespace {
void default_handler(const AssertInfo& /*info*/) { __builtin_trap(); }
// The one mutable global of eta: constant-initialised, replaced only by the application.
AssertHandler g_handler = &default_handler;
}  // namespace

AssertHandler set_assert_handler(AssertHandler handler) noexcept {
  const AssertHandler previous = g_handler;
  g_handler = handler != nullptr ? handler : &default_handler;
  return previous;
}

void assert_failed(ErrorCode code, const char* file, int line) noexcept {
  g_handler(AssertInfo{code, file, line});
}

const char* to_string(ErrorCode c) noexcept {
  switch (c) {
    case ErrorCode::None: return "none";
    case ErrorCode::IndexOutOfRange: return "index_out_of_range";
    case ErrorCode::ContainerFull: return "container_full";
    case ErrorCode::ContainerEmpty: return "container_empty";
    case ErrorCode::EigenAssert: return "eigen_assert";
    case ErrorCode::kCount: break;
  }
  return "unknown";
}

}  // namespace eta
