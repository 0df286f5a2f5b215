// The contract every radio port must pass (null, the test bus, the simulator's medium, UDP):
// call check_port_contract() from a TEST_CASE with two radios on one medium.
#pragma once
#include <doctest/doctest.h>

#include <cstdint>

#include "eta/config.hpp"
#include "eta/port/radio.hpp"

namespace eta::test {

struct PortPair {
  port::Radio a, b;
  std::uint16_t id_a = 0, id_b = 1;
  std::uint16_t id_absent = 77;       ///< an id no radio of the medium has
  bool delivers = true;               ///< false: a port that cannot carry frames (null)
  void (*settle)(void* ctx) = nullptr;  ///< called between polls (e.g. sleep 1 ms for sockets)
  void* settle_ctx = nullptr;
};

namespace detail {
inline std::int32_t poll(const PortPair& p, const port::Radio& r, std::uint8_t* buf, std::size_t cap,
                         port::RxMeta* meta, int tries) {
  for (int k = 0; k < tries; ++k) {
    const std::int32_t n = r.ops->recv(r.ctx, buf, cap, meta);
    if (n != 0) return n;
    if (p.settle != nullptr) p.settle(p.settle_ctx);
  }
  return 0;
}
}  // namespace detail

inline void check_port_contract(const PortPair& p) {
  const port::Radio& a = p.a;
  const port::Radio& b = p.b;
  REQUIRE(a.ops != nullptr);
  const bool complete = a.ops->send != nullptr && a.ops->recv != nullptr && a.ops->now_us != nullptr &&
                        a.ops->caps != nullptr;
  REQUIRE(complete);
  const std::int32_t unsupported = port::error_code(Status::NotSupported);
  if (a.ops->init != nullptr) {
    const Status s = a.ops->init(a.ctx);
    CHECK((s == Status::Ok || s == Status::NotSupported));
  }
  // The clock never runs backwards.
  std::uint64_t last = a.ops->now_us(a.ctx);
  for (int k = 0; k < 100; ++k) {
    const std::uint64_t t = a.ops->now_us(a.ctx);
    CHECK(t >= last);
    last = t;
  }
  std::uint8_t buf[256];
  port::RxMeta meta{};
  // Nothing pending: 0 (or NotSupported), never a frame.
  const std::int32_t idle = b.ops->recv(b.ctx, buf, sizeof buf, &meta);
  CHECK((idle == 0 || (!p.delivers && idle == unsupported)));
  std::uint8_t frame[kMtu];
  for (std::size_t k = 0; k < kMtu; ++k) frame[k] = static_cast<std::uint8_t>(0xA5 ^ k);
  const std::int32_t sent = a.ops->send(a.ctx, port::kBroadcastId, frame, kMtu);
  if (!p.delivers) {
    CHECK(sent == unsupported);
    CHECK(b.ops->recv(b.ctx, buf, sizeof buf, &meta) == unsupported);
    return;
  }
  REQUIRE(sent == static_cast<std::int32_t>(kMtu));
  // Broadcast arrives once, intact, with the sender's id.
  const std::int32_t got = detail::poll(p, b, buf, sizeof buf, &meta, 200);
  REQUIRE(got == static_cast<std::int32_t>(kMtu));
  for (std::size_t k = 0; k < kMtu; ++k) CHECK(buf[k] == frame[k]);
  CHECK(meta.sender == p.id_a);
  CHECK(detail::poll(p, b, buf, sizeof buf, &meta, 20) == 0);
  // Unicast: to b arrives; to an absent id does not reach b.
  frame[0] = 0x11;
  REQUIRE(a.ops->send(a.ctx, p.id_b, frame, 8) == 8);
  CHECK(detail::poll(p, b, buf, sizeof buf, &meta, 200) == 8);
  CHECK(buf[0] == 0x11);
  REQUIRE(a.ops->send(a.ctx, p.id_absent, frame, 8) == 8);
  CHECK(detail::poll(p, b, buf, sizeof buf, &meta, 20) == 0);
  // A receive buffer smaller than the frame: NoBufs, and the frame is gone.
  REQUIRE(a.ops->send(a.ctx, port::kBroadcastId, frame, 16) == 16);
  CHECK(detail::poll(p, b, buf, 4, &meta, 200) == port::error_code(Status::NoBufs));
  CHECK(detail::poll(p, b, buf, sizeof buf, &meta, 20) == 0);
  // Larger than any frame eta sends: refused with NoBufs.
  static std::uint8_t big[300] = {};
  CHECK(a.ops->send(a.ctx, port::kBroadcastId, big, sizeof big) == port::error_code(Status::NoBufs));
  CHECK(detail::poll(p, b, buf, sizeof buf, &meta, 20) == 0);
}

}  // namespace eta::test
