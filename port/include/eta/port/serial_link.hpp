// A radio port over a byte stream (a UART): packets are COBS-stuffed and end in a zero byte;
// each is [type][body][crc16 of type and body, little-endian] (eta::wire::crc16), so a line
// that drops, adds or flips bytes loses whole packets, never delivers a broken one. Radio frames
// are packets of type kFrame and keep their own CRC inside; the other types are the caller's
// (the firmware-in-the-loop control messages, eta/port/sitl.hpp). Non-blocking and heap-free:
// a transmit ring drained by poll(), a fixed queue of received frames, one control packet held
// at a time (poll() stops reading the stream while one waits).
//
// Two roles. Device (a robot): frames the peer sends become the radio's received frames
// (body: sender, rssi, rx time, frame) and the radio's send() makes frame packets (body: dest,
// frame). Host (the medium at the other end of every robot's line): every packet, frames too,
// is handed out by control(); it builds a frame for a device with frame_in_body() and reads a
// device's frame as [dest (u16)][frame].
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/config.hpp"
#include "eta/port/radio.hpp"

#ifndef ETA_SERIAL_RX_FRAMES  // received radio frames a device holds until the planner reads them
#define ETA_SERIAL_RX_FRAMES 64
#endif
#ifndef ETA_SERIAL_TX_BYTES  // transmit ring [bytes, encoded]
#define ETA_SERIAL_TX_BYTES 2048
#endif

namespace eta::port {

/// Longest encoding of len bytes (without the delimiter).
constexpr std::size_t cobs_max_encoded(std::size_t len) noexcept { return len + len / 254 + 1; }
/// COBS-encodes in[0, len) into out (no zero byte in the result). @return its length, 0 when cap is too small.
std::size_t cobs_encode(const std::uint8_t* in, std::size_t len, std::uint8_t* out, std::size_t cap) noexcept;
/// Decodes one COBS packet (without its delimiter). @return its length, -1 when `in` is no COBS
/// encoding (a zero byte, a code running past the end) or the result exceeds cap.
std::int32_t cobs_decode(const std::uint8_t* in, std::size_t len, std::uint8_t* out, std::size_t cap) noexcept;

/// A non-blocking byte stream (a UART driver, a socket).
struct ByteStream {
  /// Takes up to len bytes for transmission. @return how many it took (0: busy).
  std::size_t (*write)(void* ctx, const std::uint8_t* bytes, std::size_t len);
  /// Copies up to cap received bytes into buf. @return how many (0: none arrived).
  std::size_t (*read)(void* ctx, std::uint8_t* buf, std::size_t cap);
  void* ctx;
};

class SerialLink {
 public:
  enum class Role : std::uint8_t { Device, Host };
  static constexpr std::uint8_t kFrame = 'F';        ///< packet type of a radio frame
  static constexpr std::size_t kMaxBody = 320;        ///< longest packet body [bytes]
  static constexpr std::size_t kMaxPacket = 1 + kMaxBody + 2;
  static constexpr std::size_t kMaxEncoded = cobs_max_encoded(kMaxPacket) + 1;  ///< with the delimiter
  static constexpr std::size_t kRxFrames = ETA_SERIAL_RX_FRAMES;
  static constexpr std::size_t kTxBytes = ETA_SERIAL_TX_BYTES;
  static constexpr std::size_t kFrameOutHeader = 2;   ///< device -> host: dest (u16)
  static constexpr std::size_t kFrameInHeader = 12;   ///< host -> device: sender (u16), rssi (i16), rx time (u64) [us]
  static_assert(kMtu + kFrameInHeader <= kMaxBody, "a radio frame must fit a serial packet");

  struct Stats {
    std::uint32_t packets_in = 0, packets_out = 0;
    std::uint32_t bad_cobs = 0;       ///< a packet that is no COBS encoding
    std::uint32_t bad_crc = 0;        ///< decoded, but its CRC does not match
    std::uint32_t oversize = 0;       ///< no delimiter within kMaxEncoded bytes (discarded to the next zero)
    std::uint32_t bad_frame = 0;      ///< a frame packet too short for its header, or longer than kMtu
    std::uint32_t frames_dropped = 0; ///< the received-frame queue was full
    std::uint32_t tx_full = 0;        ///< send_packet() refused: the transmit ring was full
    /// Packets the line should never carry (any of the above but frames_dropped and tx_full).
    std::uint32_t malformed() const noexcept { return bad_cobs + bad_crc + oversize + bad_frame; }
  };
  struct Packet {
    std::uint8_t type = 0;
    const std::uint8_t* body = nullptr;
    std::size_t len = 0;
  };

  SerialLink(ByteStream io, Role role) noexcept : io_(io), role_(role) {}
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  /// Empties every queue and the decoder (the statistics stay).
  void reset() noexcept;
  /// Queues one packet. @return Ok, NoBufs (len > kMaxBody), Full (no room in the transmit ring).
  Status send_packet(std::uint8_t type, const std::uint8_t* body, std::size_t len) noexcept;
  /// One packet as it goes on the line (COBS, the delimiter included) into out[kMaxEncoded], for
  /// a writer that bypasses the ring (a fault handler). @return its length, 0 when len > kMaxBody.
  static std::size_t encode_packet(std::uint8_t type, const std::uint8_t* body, std::size_t len, std::uint8_t* out) noexcept;
  /// Host: the body of a frame packet to a device (what its radio's recv() reports as RxMeta)
  /// into out[kFrameInHeader + kMtu]. @return its length, 0 when len > kMtu.
  static std::size_t frame_in_body(const RxMeta& meta, const std::uint8_t* frame, std::size_t len, std::uint8_t* out) noexcept;
  /// Moves bytes: the transmit ring to the stream, the stream through the decoder.
  /// @return true when a control packet waits (control()).
  bool poll() noexcept;
  /// The waiting control packet; its body stays valid until pop_control().
  bool control(Packet& out) const noexcept;
  void pop_control() noexcept { has_control_ = false; }
  /// True when every queued byte has gone to the stream.
  bool tx_idle() const noexcept { return tx_count_ == 0; }
  /// The device's radio (role Device): send -> a frame packet, recv -> the received frames.
  Radio radio() noexcept { return Radio{&ops(), this}; }
  /// The radio's clock [us] (a device on a simulated line: the time its medium last said).
  void set_clock(std::uint64_t us) noexcept { clock_us_ = us; }
  std::size_t frames_waiting() const noexcept { return rx_count_; }
  const Stats& stats() const noexcept { return stats_; }

 private:
  struct RxFrame {
    RxMeta meta;
    std::uint8_t len;
    std::uint8_t bytes[kMtu];
  };
  static const RadioOps& ops() noexcept;
  void flush_tx() noexcept;
  void end_of_packet() noexcept;
  friend struct SerialLinkOps;

  ByteStream io_;
  Role role_;
  std::uint64_t clock_us_ = 0;
  std::uint8_t tx_[kTxBytes] = {};
  std::size_t tx_head_ = 0, tx_count_ = 0;
  std::uint8_t acc_[kMaxEncoded] = {};  ///< the packet being received, still encoded
  std::size_t acc_len_ = 0;
  bool discarding_ = false;             ///< skipping to the next delimiter after an oversize packet
  std::uint8_t in_[64] = {};            ///< bytes read from the stream, not decoded yet
  std::size_t in_pos_ = 0, in_len_ = 0;
  std::uint8_t control_[kMaxPacket] = {};
  std::size_t control_len_ = 0;
  bool has_control_ = false;
  RxFrame rx_[kRxFrames] = {};
  std::size_t rx_head_ = 0, rx_count_ = 0;
  Stats stats_;
};

/// Little-endian field access for packet bodies (one place for both ends of the line).
inline void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace eta::port
