// The wire format (spec section 5): explicit little-endian frames, no struct memcpy.
//
// Frame, byte offsets:
//   0 version (kVersion; kVersionAuth: authenticated)   1 type (MsgType)   2-3 sender id (u16 LE)
//   4-5 sequence (u16 LE)   6-7 planning round (u16 LE)   8.. payload
//   [kVersionAuth: 8-byte SipHash-2-4 tag over header and payload (eta/wire/auth.hpp)]
//   last 2: CRC-16/CCITT-FALSE (LE) over all before it
// Every frame stands alone: a message too large for the MTU is split into several complete
// frames (observations, directives), each decodable without the others.
// Positions: signed 16-bit fixed point, 1/kPositionScale m (7.8 mm resolution, +-256 m range);
// speeds and ranges: unsigned 16-bit, 1/kRangeScale (3.9 mm or mm/s resolution, 0..256).
// Payloads (n = item count, u8):
//   State        x y speed sensing comm                                       (10 bytes)
//   Observation  n, n x item: tag 1 target (id, x, y, required) | tag 2 obstacle | tag 3 explored
//                (lo.x lo.y hi.x hi.y)                                        (1 + 7 or 9 each)
//   Intention    as State, x y being the planned position (a receiver that missed the
//                State can still model the sender)                            (10 bytes)
//   Directive    T C A E (u8 each: the sender's score), n, n x (to u16, x, y) (5 + 6 each)
//   Assignment   n, n x target id                                             (1 + 1 each)
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/config.hpp"
#include "eta/containers/span.hpp"
#include "eta/model/world.hpp"
#include "eta/wire/auth.hpp"

namespace eta::wire {

inline constexpr std::uint8_t kVersion = 1;      ///< a plain frame
inline constexpr std::uint8_t kVersionAuth = 2;  ///< an authenticated frame (a tag before the CRC)
inline constexpr std::size_t kHeaderBytes = 8;
inline constexpr std::size_t kCrcBytes = 2;
inline constexpr std::int32_t kPositionScale = 128;  ///< fixed-point units per metre (positions)
inline constexpr std::int32_t kRangeScale = 256;     ///< units per metre or m/s (speed, ranges)
inline constexpr std::size_t kStatePayloadBytes = 10;    ///< State and Intention: x y speed sensing comm
inline constexpr std::size_t kListHeadBytes = 1;         ///< Observation, Assignment: the item count
inline constexpr std::size_t kDirectiveHeadBytes = 5;    ///< Directive: the score tag T C A E and the count
inline constexpr std::size_t kTargetItemBytes = 7;
inline constexpr std::size_t kRectItemBytes = 9;
inline constexpr std::size_t kDirectiveEntryBytes = 6;
inline constexpr std::size_t kAssignmentItemBytes = 1;
inline constexpr std::size_t kMaxFrameBytes = 255;       ///< frame lengths are 8-bit
/// The smallest MTU that carries every message (one item per frame): the Directive's.
inline constexpr std::size_t kMinMtu = kHeaderBytes + kDirectiveHeadBytes + kDirectiveEntryBytes + kCrcBytes;
static_assert(kMtu >= kMinMtu && kMtu <= kMaxFrameBytes, "ETA_MTU must be in [wire::kMinMtu, wire::kMaxFrameBytes] = [21, 255]");
/// The smallest MTU that carries every message authenticated (29).
inline constexpr std::size_t kMinMtuAuth = kMinMtu + kTagBytes;
/// The most items one frame of kMtu bytes carries (a receiver's decode buffers are this big; an
/// authenticated frame carries kTagBytes less payload).
inline constexpr std::size_t kPayloadBytes = kMtu - kHeaderBytes - kCrcBytes;
inline constexpr std::size_t kMaxObsItems = (kPayloadBytes - kListHeadBytes) / kTargetItemBytes;
inline constexpr std::size_t kMaxDirectiveEntries = (kPayloadBytes - kDirectiveHeadBytes) / kDirectiveEntryBytes;
inline constexpr std::size_t kMaxAssignmentItems = (kPayloadBytes - kListHeadBytes) / kAssignmentItemBytes;

enum class MsgType : std::uint8_t { State = 1, Observation = 2, Intention = 3, Directive = 4, Assignment = 5 };
inline constexpr std::uint8_t kMsgTypeCount = 6;  ///< one past the largest type

/// Why a frame was refused (counted per reason by receivers).
enum class [[nodiscard]] Drop : std::uint8_t {
  None = 0,
  Short,        ///< shorter than a header and CRC, or than its payload claims
  Corrupt,      ///< CRC mismatch
  Version,      ///< unknown version
  Type,         ///< unknown message type
  Malformed,    ///< payload inconsistent with its type (bad count, tag, value)
  Stale,        ///< from another planning round, or older than the replay window
  Duplicate,    ///< sequence already seen from that sender
  Overflow,     ///< no room to keep what it says (neighbour table or knowledge full)
  Auth,         ///< not authenticated, or its tag is wrong (a receiver that requires authentication)
  kCount
};
const char* to_string(Drop d) noexcept;

struct Header {
  std::uint8_t version = kVersion;
  MsgType type = MsgType::State;
  std::uint16_t sender = 0;
  std::uint16_t seq = 0;
  std::uint16_t round = 0;
};

/// Wrap-safe: true when a is later than b in a 16-bit sequence space (RFC 1982 style).
constexpr bool seq_newer(std::uint16_t a, std::uint16_t b) noexcept {
  return a != b && static_cast<std::uint16_t>(a - b) < 0x8000u;
}

std::uint16_t crc16(const std::uint8_t* data, std::size_t len) noexcept;

// ---- message contents (in floats, the library's geometry type) ----
using Pt = model::Point<float>;
struct StateMsg {
  Pt pos;
  float speed = 0, sensing = 0, comm = 0;
};
struct ObsItem {
  enum Kind : std::uint8_t { Target = 1, Obstacle = 2, Explored = 3 } kind = Target;
  std::uint8_t id = 0;        ///< target id
  std::uint8_t required = 1;  ///< target requirement
  Pt a;                       ///< target position, or rectangle lo
  Pt b;                       ///< rectangle hi
};
struct DirectiveEntry {
  std::uint16_t to = 0;
  Pt pos;
};
struct ScoreTag {  ///< the sender's score components (saturated at 255)
  std::uint8_t covered = 0, connected = 0, apart = 0, outside = 0;
};

/// Builds frames into a caller buffer of `mtu` bytes. Each put_* returns false (and writes
/// nothing) when the item does not fit the frame or a value is outside the fixed-point range.
/// With a key, frames are authenticated (kVersionAuth, the tag written by finish()).
class FrameWriter {
 public:
  FrameWriter(std::uint8_t* buf, std::size_t mtu, const AuthKey* key = nullptr) noexcept
      : buf_(buf), cap_(mtu), key_(key) {}
  void begin(const Header& h) noexcept;
  bool put_state(const StateMsg& s) noexcept;
  /// Observation / Directive / Assignment: a counted list; begin_list first, then items.
  bool begin_directives(const ScoreTag& score) noexcept;
  bool begin_list() noexcept;
  bool put_obs(const ObsItem& item) noexcept;
  bool put_directive(const DirectiveEntry& d) noexcept;
  bool put_assignment(std::uint8_t target_id) noexcept;
  std::size_t items() const noexcept { return count_pos_ ? buf_[count_pos_] : 0; }
  /// Writes the tag (with a key) and the CRC. @return the frame length.
  std::size_t finish() noexcept;

 private:
  std::size_t trailer() const noexcept { return kCrcBytes + (key_ != nullptr ? kTagBytes : 0); }
  bool room(std::size_t n) const noexcept { return len_ + n + trailer() <= cap_; }
  void u8(std::uint8_t v) noexcept { buf_[len_++] = v; }
  void u16(std::uint16_t v) noexcept;
  bool pos(const Pt& p, std::uint8_t* out) const noexcept;
  std::uint8_t* buf_;
  std::size_t cap_;
  const AuthKey* key_;
  std::size_t len_ = 0;
  std::size_t count_pos_ = 0;  ///< offset of the list count (0: no list)
};

/// A validated frame: header checked (length, CRC, version, type); payload not yet parsed, tag
/// (of an authenticated frame) not yet checked.
struct FrameView {
  Header header;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_len = 0;
  const std::uint8_t* frame = nullptr;  ///< the frame's first byte
  const std::uint8_t* tag = nullptr;    ///< kVersionAuth: the tag; else nullptr
};
Drop parse_frame(const std::uint8_t* buf, std::size_t len, FrameView& out) noexcept;
/// True when f is authenticated and its tag is right under key.
bool authentic(const FrameView& f, const AuthKey& key) noexcept;

// Payload decoders. Lists: up to `cap` items are written to out, `n` receives the count
// (out == nullptr: only checked and counted).
/// State and Intention frames.
Drop decode_state(const FrameView& f, StateMsg& out) noexcept;
Drop decode_observations(const FrameView& f, ObsItem* out, std::size_t cap, std::size_t& n) noexcept;
Drop decode_directives(const FrameView& f, ScoreTag& score, DirectiveEntry* out, std::size_t cap,
                       std::size_t& n) noexcept;
Drop decode_assignment(const FrameView& f, std::uint8_t* out, std::size_t cap, std::size_t& n) noexcept;

/// Any message's contents, decoded once; sized so that a frame of kMtu bytes always fits.
struct Message {
  MsgType type = MsgType::State;
  StateMsg state;                                 ///< State, Intention
  ScoreTag score;                                 ///< Directive
  std::size_t count = 0;                          ///< list items (Observation, Directive, Assignment)
  ObsItem obs[kMaxObsItems];                      ///< Observation
  DirectiveEntry directives[kMaxDirectiveEntries];  ///< Directive
  std::uint8_t ids[kMaxAssignmentItems] = {};     ///< Assignment: target ids
};
/// Validates and decodes a parsed frame's payload for its type in one pass (Drop::None: valid).
/// A frame longer than kMtu is Overflow (its list would not fit out).
Drop decode(const FrameView& f, Message& out) noexcept;

/// Per-sender replay protection: accepts each sequence number once, within a 32-frame window
/// behind the newest seen; older frames are Stale, repeats Duplicate.
class ReplayWindow {
 public:
  Drop accept(std::uint16_t seq) noexcept;
  void reset() noexcept { valid_ = false; }

 private:
  std::uint16_t newest_ = 0;
  std::uint32_t seen_ = 0;  ///< bit d: newest - d was seen
  bool valid_ = false;
};

}  // namespace eta::wire
