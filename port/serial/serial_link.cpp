#include "eta/port/serial_link.hpp"

#include <cstring>

#include "eta/wire/codec.hpp"

namespace eta::port {

std::size_t cobs_encode(const std::uint8_t* in, std::size_t len, std::uint8_t* out, std::size_t cap) noexcept {
  if (cap < cobs_max_encoded(len)) return 0;
  std::size_t code_at = 0, o = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < len; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
      continue;
    }
    out[o++] = in[i];
    if (++code == 0xFF) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    }
  }
  out[code_at] = code;
  return o;
}

std::int32_t cobs_decode(const std::uint8_t* in, std::size_t len, std::uint8_t* out, std::size_t cap) noexcept {
  std::size_t i = 0, o = 0;
  while (i < len) {
    const std::uint8_t code = in[i++];
    if (code == 0 || i + code - 1u > len) return -1;
    for (std::uint8_t k = 1; k < code; ++k) {
      if (in[i] == 0 || o == cap) return -1;
      out[o++] = in[i++];
    }
    if (code != 0xFF && i < len) {
      if (o == cap) return -1;
      out[o++] = 0;
    }
  }
  return static_cast<std::int32_t>(o);
}

void SerialLink::reset() noexcept {
  tx_head_ = tx_count_ = 0;
  acc_len_ = 0;
  discarding_ = false;
  in_pos_ = in_len_ = 0;
  has_control_ = false;
  rx_head_ = rx_count_ = 0;
}

std::size_t SerialLink::encode_packet(std::uint8_t type, const std::uint8_t* body, std::size_t len, std::uint8_t* out) noexcept {
  if (len > kMaxBody) return 0;
  std::uint8_t raw[kMaxPacket];
  raw[0] = type;
  if (len > 0) std::memcpy(raw + 1, body, len);
  put_u16(raw + 1 + len, wire::crc16(raw, 1 + len));
  const std::size_t n = cobs_encode(raw, len + 3, out, kMaxEncoded - 1);
  out[n] = 0;
  return n + 1;
}

std::size_t SerialLink::frame_in_body(const RxMeta& meta, const std::uint8_t* frame, std::size_t len, std::uint8_t* out) noexcept {
  if (len > kMtu) return 0;
  put_u16(out, meta.sender);
  put_u16(out + 2, static_cast<std::uint16_t>(meta.rssi_dbm));
  put_u64(out + 4, meta.rx_time_us);
  if (len > 0) std::memcpy(out + kFrameInHeader, frame, len);
  return kFrameInHeader + len;
}

Status SerialLink::send_packet(std::uint8_t type, const std::uint8_t* body, std::size_t len) noexcept {
  std::uint8_t enc[kMaxEncoded];
  const std::size_t n = encode_packet(type, body, len, enc);
  if (n == 0) return Status::NoBufs;
  if (n > kTxBytes - tx_count_) {
    flush_tx();  // make room if the stream takes bytes now
    if (n > kTxBytes - tx_count_) {
      ++stats_.tx_full;
      return Status::Full;
    }
  }
  for (std::size_t k = 0; k < n; ++k) tx_[(tx_head_ + tx_count_ + k) % kTxBytes] = enc[k];
  tx_count_ += n;
  ++stats_.packets_out;
  flush_tx();
  return Status::Ok;
}

void SerialLink::flush_tx() noexcept {
  while (tx_count_ > 0) {
    const std::size_t run = tx_head_ + tx_count_ <= kTxBytes ? tx_count_ : kTxBytes - tx_head_;
    const std::size_t took = io_.write(io_.ctx, tx_ + tx_head_, run);
    if (took == 0) return;
    tx_head_ = (tx_head_ + took) % kTxBytes;
    tx_count_ -= took;
  }
}

void SerialLink::end_of_packet() noexcept {
  std::uint8_t raw[kMaxPacket];
  const std::int32_t n = cobs_decode(acc_, acc_len_, raw, sizeof raw);
  acc_len_ = 0;
  if (n < 0) {
    ++stats_.bad_cobs;
    return;
  }
  const auto len = static_cast<std::size_t>(n);
  if (len < 3 || get_u16(raw + len - 2) != wire::crc16(raw, len - 2)) {
    ++stats_.bad_crc;
    return;
  }
  ++stats_.packets_in;
  if (role_ == Role::Device && raw[0] == kFrame) {
    if (len < 3 + kFrameInHeader || len - 3 - kFrameInHeader > kMtu) {
      ++stats_.bad_frame;
      return;
    }
    if (rx_count_ == kRxFrames) {
      ++stats_.frames_dropped;
      return;
    }
    const std::size_t frame = len - 3 - kFrameInHeader;
    RxFrame& f = rx_[(rx_head_ + rx_count_) % kRxFrames];
    const std::uint8_t* b = raw + 1;
    f.meta = RxMeta{get_u16(b), static_cast<std::int16_t>(get_u16(b + 2)), get_u64(b + 4)};
    f.len = static_cast<std::uint8_t>(frame);
    std::memcpy(f.bytes, b + kFrameInHeader, frame);
    ++rx_count_;
    return;
  }
  std::memcpy(control_, raw, len - 2);
  control_len_ = len - 2;
  has_control_ = true;
}

bool SerialLink::poll() noexcept {
  flush_tx();
  while (!has_control_) {
    if (in_pos_ == in_len_) {
      in_pos_ = 0;
      in_len_ = io_.read(io_.ctx, in_, sizeof in_);
      if (in_len_ == 0) break;
    }
    const std::uint8_t b = in_[in_pos_++];
    if (b == 0) {
      if (discarding_) {
        discarding_ = false;
        acc_len_ = 0;
      } else if (acc_len_ > 0) {
        end_of_packet();
      }
      continue;
    }
    if (discarding_) continue;
    if (acc_len_ == sizeof acc_) {
      ++stats_.oversize;
      discarding_ = true;
      acc_len_ = 0;
      continue;
    }
    acc_[acc_len_++] = b;
  }
  return has_control_;
}

bool SerialLink::control(Packet& out) const noexcept {
  if (!has_control_) return false;
  out = Packet{control_[0], control_ + 1, control_len_ - 1};
  return true;
}

struct SerialLinkOps {
  static Status init(void*) { return Status::Ok; }
  static std::int32_t send(void* ctx, std::uint16_t dest, const std::uint8_t* frame, std::size_t len) {
    auto* l = static_cast<SerialLink*>(ctx);
    if (len > kMtu) return error_code(Status::NoBufs);
    std::uint8_t body[SerialLink::kFrameOutHeader + kMtu];
    put_u16(body, dest);
    std::memcpy(body + SerialLink::kFrameOutHeader, frame, len);
    const Status s = l->send_packet(SerialLink::kFrame, body, SerialLink::kFrameOutHeader + len);
    return s == Status::Ok ? static_cast<std::int32_t>(len) : error_code(s);
  }
  static std::int32_t recv(void* ctx, std::uint8_t* buf, std::size_t cap, RxMeta* meta) {
    auto* l = static_cast<SerialLink*>(ctx);
    (void)l->poll();
    if (l->rx_count_ == 0) return 0;
    const SerialLink::RxFrame& f = l->rx_[l->rx_head_];
    l->rx_head_ = (l->rx_head_ + 1) % SerialLink::kRxFrames;
    --l->rx_count_;
    if (f.len > cap) return error_code(Status::NoBufs);
    std::memcpy(buf, f.bytes, f.len);
    if (meta != nullptr) *meta = f.meta;
    return f.len;
  }
  static std::uint64_t now(void* ctx) { return static_cast<SerialLink*>(ctx)->clock_us_; }
  static RadioCaps caps(void*) { return RadioCaps{0, 1}; }
};

const RadioOps& SerialLink::ops() noexcept {
  static constexpr RadioOps kOps{&SerialLinkOps::init, &SerialLinkOps::send, &SerialLinkOps::recv, &SerialLinkOps::now,
                                 &SerialLinkOps::caps};
  return kOps;
}

}  // namespace eta::port
