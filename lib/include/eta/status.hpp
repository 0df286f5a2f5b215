// Expected outcomes of library calls. Contract violations go to ETA_ASSERT (assert.hpp) instead.
#pragma once
#include <cstdint>

namespace eta {

enum class [[nodiscard]] Status : std::int8_t {
  Ok = 0,
  Full = -1,             ///< a fixed-capacity container or queue has no room
  Empty = -2,            ///< nothing to pop / read
  OutOfRange = -3,       ///< an index or value outside its documented range
  InvalidArgument = -4,  ///< NaN/inf or otherwise malformed input
  NotSupported = -5,     ///< the operation is not provided (e.g. by a port)
  NoBufs = -6,           ///< the caller's buffer is too small
  CapacityExceeded = -7, ///< the instance is larger than the compile-time capacity
  Unavailable = -8,      ///< a platform resource (socket, middleware) could not be opened or used
  kCount = 9             ///< number of statuses (sentinel, not a status)
};

/// Static name of a status ("ok", "full", ...); "unknown" for values outside the enum.
const char* to_string(Status s) noexcept;

constexpr bool ok(Status s) noexcept { return s == Status::Ok; }

}  // namespace eta
