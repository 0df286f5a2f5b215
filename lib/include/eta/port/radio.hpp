// The radio and clock contract between eta and a platform. A port fills a RadioOps table and
// owns an opaque context; lib/ only ever calls through this header. Vendor headers belong in
// the port's own .cpp, never here.
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/status.hpp"

namespace eta::port {

inline constexpr std::uint16_t kBroadcastId = 0xFFFF;  ///< destination id meaning "every robot in range"

/// What the port knows about one received frame.
struct RxMeta {
  std::uint16_t sender;      ///< link-layer sender id (0..65534)
  std::int16_t rssi_dbm;     ///< received signal strength [dBm]; 0 when unknown
  std::uint64_t rx_time_us;  ///< port clock at reception [us]
};

/// Optional features of a port.
struct RadioCaps {
  std::uint8_t reliable : 1;   ///< frames are retransmitted by the link
  std::uint8_t broadcast : 1;  ///< kBroadcastId reaches every robot in range in one send
};

/// Every function gets the port's opaque context. Byte counts are >= 0; errors are the
/// negative value of an eta::Status (e.g. -NotSupported), never a crash.
struct RadioOps {
  Status (*init)(void* ctx);
  /// Sends len bytes to robot `dest` or kBroadcastId. @return len, or -Status (NoBufs: len too
  /// large for the link; Full: transmit queue full).
  std::int32_t (*send)(void* ctx, std::uint16_t dest, const std::uint8_t* frame, std::size_t len);
  /// Non-blocking: copies one received frame into buf. @return its length, 0 when nothing is
  /// pending, or -Status (NoBufs: cap is smaller than the frame, which is dropped).
  std::int32_t (*recv)(void* ctx, std::uint8_t* buf, std::size_t cap, RxMeta* meta);
  /// Monotonic clock [us].
  std::uint64_t (*now_us)(void* ctx);
  RadioCaps (*caps)(void* ctx);
};

/// A port instance: the operations and the context they act on.
struct Radio {
  const RadioOps* ops;
  void* ctx;
};

constexpr std::int32_t error_code(Status s) noexcept { return static_cast<std::int32_t>(s); }

}  // namespace eta::port
