#include "eta/assert.hpp"
#include "eta/status.hpp"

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

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::Full: return "full";
    case Status::Empty: return "empty";
    case Status::Timeout: return "timeout";
    case Status::OutOfRange: return "out_of_range";
    case Status::InvalidArgument: return "invalid_argument";
    case Status::NotSupported: return "not_supported";
    case Status::NoBufs: return "no_bufs";
    case Status::CapacityExceeded: return "capacity_exceeded";
    case Status::Corrupt: return "corrupt";
    case Status::Unavailable: return "unavailable";
    case Status::kCount: break;
  }
  return "unknown";
}

const char* to_string(ErrorCode c) noexcept {
  switch (c) {
    case ErrorCode::None: return "none";
    case ErrorCode::IndexOutOfRange: return "index_out_of_range";
    case ErrorCode::ContainerFull: return "container_full";
    case ErrorCode::ContainerEmpty: return "container_empty";
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::EigenAssert: return "eigen_assert";
    case ErrorCode::SolverInternal: return "solver_internal";
    case ErrorCode::kCount: break;
  }
  return "unknown";
}

}  // namespace eta
