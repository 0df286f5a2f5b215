#include "eta/status.hpp"

namespace eta {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::Full: return "full";
    case Status::Empty: return "empty";
    case Status::OutOfRange: return "out_of_range";
    case Status::InvalidArgument: return "invalid_argument";
    case Status::NotSupported: return "not_supported";
    case Status::NoBufs: return "no_bufs";
    case Status::CapacityExceeded: return "capacity_exceeded";
    case Status::Unavailable: return "unavailable";
    case Status::kCount: break;
  }
  return "unknown";
}

}  // namespace eta
