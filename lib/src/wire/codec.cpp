#include "eta/wire/codec.hpp"

#include "eta/detail/numeric.hpp"

namespace eta::wire {
namespace {

std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
float get_pos(const std::uint8_t* p) noexcept {
  return static_cast<float>(static_cast<std::int16_t>(get_u16(p))) / static_cast<float>(kPositionScale);
}
float get_range(const std::uint8_t* p) noexcept {
  return static_cast<float>(get_u16(p)) / static_cast<float>(kRangeScale);
}
/// Rounds v * scale to the nearest integer in [lo, hi]; false outside (or not finite).
bool to_fixed(float v, std::int32_t scale, std::int32_t lo, std::int32_t hi, std::int32_t* out) noexcept {
  if (!detail::finite(v)) return false;
  const float s = v * static_cast<float>(scale);
  const float r = s >= 0 ? s + 0.5f : s - 0.5f;
  if (r < static_cast<float>(lo) || r >= static_cast<float>(hi) + 1.0f) return false;
  *out = static_cast<std::int32_t>(r);
  return true;
}
bool list_type(MsgType t) noexcept {
  return t == MsgType::Observation || t == MsgType::Directive || t == MsgType::Assignment;
}

}  // namespace

const char* to_string(Drop d) noexcept {
  switch (d) {
    case Drop::None: return "none";
    case Drop::Short: return "short";
    case Drop::Corrupt: return "corrupt";
    case Drop::Version: return "version";
    case Drop::Type: return "type";
    case Drop::Malformed: return "malformed";
    case Drop::Stale: return "stale";
    case Drop::Duplicate: return "duplicate";
    case Drop::Overflow: return "overflow";
    case Drop::Auth: return "auth";
    case Drop::kCount: break;
  }
  return "unknown";
}

std::uint16_t crc16(const std::uint8_t* data, std::size_t len) noexcept {
  std::uint16_t crc = 0xFFFF;  // CRC-16/CCITT-FALSE: poly 0x1021, no reflection, no final xor
  for (std::size_t i = 0; i < len; ++i) {
    std::uint32_t c = crc ^ (std::uint32_t{data[i]} << 8u);
    for (int b = 0; b < 8; ++b) c = (c & 0x8000u) != 0 ? (c << 1u) ^ 0x1021u : c << 1u;
    crc = static_cast<std::uint16_t>(c & 0xFFFFu);
  }
  return crc;
}

void FrameWriter::u16(std::uint16_t v) noexcept {
  u8(static_cast<std::uint8_t>(v & 0xFF));
  u8(static_cast<std::uint8_t>(v >> 8));
}

bool FrameWriter::pos(const Pt& p, std::uint8_t* out) const noexcept {
  std::int32_t x = 0, y = 0;
  if (!to_fixed(p.x, kPositionScale, -32768, 32767, &x) || !to_fixed(p.y, kPositionScale, -32768, 32767, &y)) {
    return false;
  }
  const auto ux = static_cast<std::uint16_t>(x), uy = static_cast<std::uint16_t>(y);
  out[0] = static_cast<std::uint8_t>(ux & 0xFF);
  out[1] = static_cast<std::uint8_t>(ux >> 8);
  out[2] = static_cast<std::uint8_t>(uy & 0xFF);
  out[3] = static_cast<std::uint8_t>(uy >> 8);
  return true;
}

void FrameWriter::begin(const Header& h) noexcept {
  len_ = 0;
  count_pos_ = 0;
  u8(key_ != nullptr ? kVersionAuth : h.version);
  u8(static_cast<std::uint8_t>(h.type));
  u16(h.sender);
  u16(h.seq);
  u16(h.round);
}

bool FrameWriter::put_state(const StateMsg& s) noexcept {
  std::uint8_t b[kStatePayloadBytes];
  std::int32_t v[3] = {};
  if (!room(kStatePayloadBytes) || !pos(s.pos, b) || !to_fixed(s.speed, kRangeScale, 0, 65535, &v[0]) ||
      !to_fixed(s.sensing, kRangeScale, 1, 65535, &v[1]) || !to_fixed(s.comm, kRangeScale, 1, 65535, &v[2])) {
    return false;
  }
  for (int i = 0; i < 4; ++i) u8(b[i]);
  for (int i = 0; i < 3; ++i) u16(static_cast<std::uint16_t>(v[i]));
  return true;
}

bool FrameWriter::begin_list() noexcept {
  if (!room(1)) return false;
  count_pos_ = len_;
  u8(0);
  return true;
}

bool FrameWriter::begin_directives(const ScoreTag& s) noexcept {
  if (!room(kDirectiveHeadBytes)) return false;
  u8(s.covered);
  u8(s.connected);
  u8(s.apart);
  u8(s.outside);
  return begin_list();
}

bool FrameWriter::put_obs(const ObsItem& item) noexcept {
  if (count_pos_ == 0 || buf_[count_pos_] == 255) return false;
  std::uint8_t b[9];
  if (item.kind == ObsItem::Target) {
    if (!room(kTargetItemBytes) || item.required == 0 || !pos(item.a, b)) return false;
    u8(ObsItem::Target);
    u8(item.id);
    for (int i = 0; i < 4; ++i) u8(b[i]);
    u8(item.required);
  } else if (item.kind == ObsItem::Obstacle || item.kind == ObsItem::Explored) {
    if (!room(kRectItemBytes) || !pos(item.a, b) || !pos(item.b, b + 4)) return false;
    u8(item.kind);
    for (int i = 0; i < 8; ++i) u8(b[i]);
  } else {
    return false;
  }
  ++buf_[count_pos_];
  return true;
}

bool FrameWriter::put_directive(const DirectiveEntry& d) noexcept {
  std::uint8_t b[4];
  if (count_pos_ == 0 || buf_[count_pos_] == 255 || !room(kDirectiveEntryBytes) || !pos(d.pos, b)) return false;
  u16(d.to);
  for (int i = 0; i < 4; ++i) u8(b[i]);
  ++buf_[count_pos_];
  return true;
}

bool FrameWriter::put_assignment(std::uint8_t target_id) noexcept {
  if (count_pos_ == 0 || buf_[count_pos_] == 255 || !room(1)) return false;
  u8(target_id);
  ++buf_[count_pos_];
  return true;
}

std::size_t FrameWriter::finish() noexcept {
  if (key_ != nullptr) {
    make_tag(*key_, buf_, len_, buf_ + len_);
    len_ += kTagBytes;
  }
  const std::uint16_t crc = crc16(buf_, len_);
  u16(crc);
  return len_;
}

Drop parse_frame(const std::uint8_t* buf, std::size_t len, FrameView& out) noexcept {
  if (buf == nullptr || len < kHeaderBytes + kCrcBytes) return Drop::Short;
  if (crc16(buf, len - kCrcBytes) != get_u16(buf + len - kCrcBytes)) return Drop::Corrupt;
  if (buf[0] != kVersion && buf[0] != kVersionAuth) return Drop::Version;
  const std::size_t tag = buf[0] == kVersionAuth ? kTagBytes : 0;
  if (len < kHeaderBytes + tag + kCrcBytes) return Drop::Short;
  if (buf[1] == 0 || buf[1] >= kMsgTypeCount) return Drop::Type;
  out.header.version = buf[0];
  out.header.type = static_cast<MsgType>(buf[1]);
  out.header.sender = get_u16(buf + 2);
  out.header.seq = get_u16(buf + 4);
  out.header.round = get_u16(buf + 6);
  out.payload = buf + kHeaderBytes;
  out.payload_len = len - kHeaderBytes - kCrcBytes - tag;
  out.frame = buf;
  out.tag = tag != 0 ? buf + len - kCrcBytes - tag : nullptr;
  const bool state = out.header.type == MsgType::State || out.header.type == MsgType::Intention;
  const std::size_t fixed = state ? kStatePayloadBytes : out.header.type == MsgType::Directive ? kDirectiveHeadBytes : kListHeadBytes;
  if (out.payload_len < fixed) return Drop::Short;
  if (!list_type(out.header.type) && out.payload_len != fixed) return Drop::Malformed;
  return Drop::None;
}

bool authentic(const FrameView& f, const AuthKey& key) noexcept {
  return f.tag != nullptr && f.frame != nullptr && tag_matches(key, f.frame, static_cast<std::size_t>(f.tag - f.frame), f.tag);
}

Drop decode_state(const FrameView& f, StateMsg& out) noexcept {
  if ((f.header.type != MsgType::State && f.header.type != MsgType::Intention) || f.payload_len != kStatePayloadBytes) {
    return Drop::Malformed;
  }
  const std::uint8_t* p = f.payload;
  StateMsg s;
  s.pos = Pt{get_pos(p), get_pos(p + 2)};
  s.speed = get_range(p + 4);
  s.sensing = get_range(p + 6);
  s.comm = get_range(p + 8);
  if (s.sensing <= 0 || s.comm <= 0) return Drop::Malformed;
  out = s;
  return Drop::None;
}

Drop decode_observations(const FrameView& f, ObsItem* out, std::size_t cap, std::size_t& n) noexcept {
  n = 0;
  if (f.header.type != MsgType::Observation || f.payload_len < 1) return Drop::Malformed;
  const std::size_t count = f.payload[0];
  std::size_t at = 1;
  for (std::size_t k = 0; k < count; ++k) {
    if (at >= f.payload_len) return Drop::Malformed;
    const std::uint8_t* p = f.payload + at;
    ObsItem item;
    if (p[0] == ObsItem::Target) {
      if (at + kTargetItemBytes > f.payload_len || p[6] == 0) return Drop::Malformed;
      item.kind = ObsItem::Target;
      item.id = p[1];
      item.a = Pt{get_pos(p + 2), get_pos(p + 4)};
      item.required = p[6];
      at += kTargetItemBytes;
    } else if (p[0] == ObsItem::Obstacle || p[0] == ObsItem::Explored) {
      if (at + kRectItemBytes > f.payload_len) return Drop::Malformed;
      item.kind = static_cast<ObsItem::Kind>(p[0]);
      item.a = Pt{get_pos(p + 1), get_pos(p + 3)};
      item.b = Pt{get_pos(p + 5), get_pos(p + 7)};
      if (!(item.a.x < item.b.x && item.a.y < item.b.y)) return Drop::Malformed;
      at += kRectItemBytes;
    } else {
      return Drop::Malformed;
    }
    if (out != nullptr && n < cap) out[n] = item;
    ++n;
  }
  if (at != f.payload_len) return Drop::Malformed;
  if (out != nullptr && n > cap) return Drop::Overflow;
  return Drop::None;
}

Drop decode_directives(const FrameView& f, ScoreTag& score, DirectiveEntry* out, std::size_t cap,
                       std::size_t& n) noexcept {
  n = 0;
  if (f.header.type != MsgType::Directive || f.payload_len < kDirectiveHeadBytes) return Drop::Malformed;
  const std::size_t count = f.payload[kDirectiveHeadBytes - 1];
  if (f.payload_len != kDirectiveHeadBytes + count * kDirectiveEntryBytes) return Drop::Malformed;
  score = ScoreTag{f.payload[0], f.payload[1], f.payload[2], f.payload[3]};
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint8_t* p = f.payload + kDirectiveHeadBytes + k * kDirectiveEntryBytes;
    if (out != nullptr && n < cap) out[n] = DirectiveEntry{get_u16(p), Pt{get_pos(p + 2), get_pos(p + 4)}};
    ++n;
  }
  return out != nullptr && n > cap ? Drop::Overflow : Drop::None;
}

Drop decode_assignment(const FrameView& f, std::uint8_t* out, std::size_t cap, std::size_t& n) noexcept {
  n = 0;
  if (f.header.type != MsgType::Assignment || f.payload_len < 1) return Drop::Malformed;
  const std::size_t count = f.payload[0];
  if (f.payload_len != 1 + count) return Drop::Malformed;
  for (std::size_t k = 0; k < count; ++k) {
    if (out != nullptr && n < cap) out[n] = f.payload[1 + k];
    ++n;
  }
  return out != nullptr && n > cap ? Drop::Overflow : Drop::None;
}

Drop decode(const FrameView& f, Message& out) noexcept {
  out.type = f.header.type;
  out.count = 0;
  switch (f.header.type) {
    case MsgType::State:
    case MsgType::Intention: return decode_state(f, out.state);
    case MsgType::Observation: return decode_observations(f, out.obs, kMaxObsItems, out.count);
    case MsgType::Directive: return decode_directives(f, out.score, out.directives, kMaxDirectiveEntries, out.count);
    case MsgType::Assignment: return decode_assignment(f, out.ids, kMaxAssignmentItems, out.count);
  }
  return Drop::Type;
}

Drop ReplayWindow::accept(std::uint16_t seq) noexcept {
  if (!valid_) {
    valid_ = true;
    newest_ = seq;
    seen_ = 1;
    return Drop::None;
  }
  if (seq_newer(seq, newest_)) {
    const std::uint16_t shift = static_cast<std::uint16_t>(seq - newest_);
    seen_ = shift >= 32 ? 1u : (seen_ << shift) | 1u;
    newest_ = seq;
    return Drop::None;
  }
  const std::uint16_t back = static_cast<std::uint16_t>(newest_ - seq);
  if (back >= 32) return Drop::Stale;
  const std::uint32_t bit = 1u << back;
  if ((seen_ & bit) != 0) return Drop::Duplicate;
  seen_ |= bit;
  return Drop::None;
}

}  // namespace eta::wire
