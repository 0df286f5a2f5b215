// The clock of the POSIX-hosted ports (private to port/; not an installed header).
// CLOCK_MONOTONIC is the ports' now_us(); socket and DDS timestamps are CLOCK_REALTIME and are
// mapped onto it by the current offset between the two clocks.
#pragma once
#include <time.h>

#include <cstdint>

namespace eta::port::posix {

inline std::int64_t clock_ns(clockid_t c) noexcept {
  timespec ts{};
  ::clock_gettime(c, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + static_cast<std::int64_t>(ts.tv_nsec);
}

/// CLOCK_MONOTONIC [us].
inline std::uint64_t monotonic_us() noexcept { return static_cast<std::uint64_t>(clock_ns(CLOCK_MONOTONIC) / 1000); }

/// A CLOCK_REALTIME time [ns] on the CLOCK_MONOTONIC scale [us]; times in the future of now
/// (clock adjustments) are taken as now.
inline std::uint64_t realtime_to_monotonic_us(std::int64_t realtime_ns) noexcept {
  const std::int64_t mono = clock_ns(CLOCK_MONOTONIC), real = clock_ns(CLOCK_REALTIME);
  const std::int64_t ago = real - realtime_ns;
  const std::int64_t t = ago > 0 ? mono - ago : mono;
  return t > 0 ? static_cast<std::uint64_t>(t / 1000) : 0;
}

}  // namespace eta::port::posix
