// The POSIX UDP port on 127.0.0.1: the port contract, source filtering, bad configurations.
#include <doctest/doctest.h>

#include <cerrno>
#include <chrono>
#include <initializer_list>
#include <thread>

#include "eta/port/posix_udp.hpp"
#include "port_contract.hpp"
#include "../support/test_profile.hpp"

namespace {

using eta::Status;
using eta::port::UdpEndpoint;
using eta::port::UdpPort;

void sleep_1ms(void*) { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

/// Binds a port on an ephemeral loopback port.
void open_port(UdpPort& p, std::uint16_t id) {
  p = UdpPort{};
  p.self = UdpEndpoint{id, eta::port::kIpv4Loopback, 0};
  REQUIRE(eta::port::posix_udp_ops().init(&p) == Status::Ok);
  REQUIRE(p.self.udp_port != 0);
}

std::int32_t poll_recv(UdpPort& p, std::uint8_t* buf, std::size_t cap, eta::port::RxMeta* meta) {
  for (int k = 0; k < 200; ++k) {
    const std::int32_t n = eta::port::posix_udp_ops().recv(&p, buf, cap, meta);
    if (n != 0) return n;
    sleep_1ms(nullptr);
  }
  return 0;
}

}  // namespace

TEST_SUITE("port") {
  TEST_CASE("udp port: the port contract over 127.0.0.1") {
    static UdpPort a, b;
    open_port(a, 1);
    open_port(b, 2);
    for (UdpPort* p : {&a, &b}) {
      REQUIRE(eta::port::udp_add_peer(*p, a.self) == Status::Ok);
      REQUIRE(eta::port::udp_add_peer(*p, b.self) == Status::Ok);
    }
    eta::test::PortPair pair{eta::port::udp_radio(a), eta::port::udp_radio(b)};
    pair.id_a = 1;
    pair.id_b = 2;
    pair.settle = &sleep_1ms;
    // The contract calls init again: the port rebinds the port it was given.
    eta::test::check_port_contract(pair);
    CHECK(a.stats.tx_datagrams == 3);  // two broadcasts and one unicast to b; none to the absent id
    CHECK(b.stats.rx_oversize == 1);
    eta::port::udp_close(a);
    eta::port::udp_close(b);
  }

  TEST_CASE("udp port: datagrams from outside the team are dropped and counted") {
    static UdpPort a, b, stranger;
    open_port(a, 1);
    open_port(b, 2);
    open_port(stranger, 9);
    for (UdpPort* p : {&a, &b}) {
      REQUIRE(eta::port::udp_add_peer(*p, a.self) == Status::Ok);
      REQUIRE(eta::port::udp_add_peer(*p, b.self) == Status::Ok);
    }
    REQUIRE(eta::port::udp_add_peer(stranger, b.self) == Status::Ok);  // it knows b; b does not know it
    // Linux switches receive timestamps on asynchronously: give it a moment after init.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::uint8_t frame[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    const std::uint64_t sent_at = eta::port::posix_udp_ops().now_us(&a);
    REQUIRE(eta::port::posix_udp_ops().send(&stranger, 2, frame, sizeof frame) == 8);
    REQUIRE(eta::port::posix_udp_ops().send(&a, 2, frame, sizeof frame) == 8);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    const std::uint64_t read_at = eta::port::posix_udp_ops().now_us(&a);
    std::uint8_t buf[64];
    eta::port::RxMeta meta{};
    CHECK(poll_recv(b, buf, sizeof buf, &meta) == 8);
    CHECK(meta.sender == 1);  // the stranger's datagram was skipped, a's delivered
    CHECK(b.stats.rx_unknown_source == 1);
    CHECK(b.stats.rx_frames == 1);
    // The kernel's arrival time on the port clock: after the send, well before it was read.
    CHECK(meta.rx_time_us + 2000 >= sent_at);  // (the realtime -> monotonic mapping: within 2 ms)
    CHECK(meta.rx_time_us + 20000 <= read_at);
    for (UdpPort* p : {&a, &b, &stranger}) eta::port::udp_close(*p);
  }

  TEST_CASE("udp port: bad configurations get a status and leave the port as it was") {
    static UdpPort a, b;
    a = UdpPort{};
    a.self = UdpEndpoint{1, eta::port::kIpv4Loopback, 0};
    // Before init: no socket.
    std::uint8_t buf[16] = {};
    CHECK(eta::port::posix_udp_ops().send(&a, 2, buf, 4) == eta::port::error_code(Status::Unavailable));
    CHECK(eta::port::posix_udp_ops().recv(&a, buf, sizeof buf, nullptr) == eta::port::error_code(Status::Unavailable));
    // Peer table: broadcast id, port 0 and duplicates refused; full at kUdpMaxPeers.
    CHECK(eta::port::udp_add_peer(a, UdpEndpoint{eta::port::kBroadcastId, eta::port::kIpv4Loopback, 5000}) == Status::InvalidArgument);
    CHECK(eta::port::udp_add_peer(a, UdpEndpoint{3, eta::port::kIpv4Loopback, 0}) == Status::InvalidArgument);
    for (std::uint16_t k = 0; k < eta::port::kUdpMaxPeers; ++k) {
      REQUIRE(eta::port::udp_add_peer(a, UdpEndpoint{k, eta::port::kIpv4Loopback, static_cast<std::uint16_t>(40000 + k)}) == Status::Ok);
    }
    CHECK(eta::port::udp_add_peer(a, UdpEndpoint{5, eta::port::kIpv4Loopback, 41000}) == Status::InvalidArgument);
    CHECK(eta::port::udp_add_peer(a, UdpEndpoint{500, eta::port::kIpv4Loopback, 41000}) == Status::Full);
    CHECK(a.peer_count == eta::port::kUdpMaxPeers);
    // A port already bound by someone else: Unavailable with the errno, no socket kept.
    open_port(b, 2);
    a.self.udp_port = b.self.udp_port;
    CHECK(eta::port::posix_udp_ops().init(&a) == Status::Unavailable);
    CHECK(a.stats.last_errno == EADDRINUSE);
    CHECK(a.fd < 0);
    // Frames larger than any eta frame are refused before they reach the socket.
    static std::uint8_t big[256] = {};
    REQUIRE(eta::port::udp_add_peer(b, UdpEndpoint{1, eta::port::kIpv4Loopback, 40001}) == Status::Ok);
    CHECK(eta::port::posix_udp_ops().send(&b, eta::port::kBroadcastId, big, sizeof big) == eta::port::error_code(Status::NoBufs));
    CHECK(b.stats.tx_datagrams == 0);
    eta::port::udp_close(b);
    eta::port::udp_close(b);  // idempotent
    CHECK(b.fd < 0);
  }

  TEST_CASE("udp port: no heap allocation from init to close") {
    static UdpPort a, b;
    a = UdpPort{};
    b = UdpPort{};
    a.self = UdpEndpoint{1, eta::port::kIpv4Loopback, 0};
    b.self = UdpEndpoint{2, eta::port::kIpv4Loopback, 0};
    static std::uint8_t frame[64] = {3}, buf[256];
    eta::port::RxMeta meta{};
    std::int32_t got = 0;
    const std::uint64_t before = eta::test::heap_calls();
    const Status sa = eta::port::posix_udp_ops().init(&a), sb = eta::port::posix_udp_ops().init(&b);
    const Status pa = eta::port::udp_add_peer(a, b.self), pb = eta::port::udp_add_peer(b, a.self);
    const std::int32_t sent = eta::port::posix_udp_ops().send(&a, eta::port::kBroadcastId, frame, sizeof frame);
    for (int k = 0; k < 200 && got == 0; ++k) {
      got = eta::port::posix_udp_ops().recv(&b, buf, sizeof buf, &meta);
      if (got == 0) sleep_1ms(nullptr);
    }
    const std::uint64_t now = eta::port::posix_udp_ops().now_us(&a);
    eta::port::udp_close(a);
    eta::port::udp_close(b);
    const std::uint64_t after = eta::test::heap_calls();
    REQUIRE(eta::test::heap_counting_enabled());
    CHECK(after == before);
    CHECK(sa == Status::Ok);
    CHECK(sb == Status::Ok);
    CHECK(pa == Status::Ok);
    CHECK(pb == Status::Ok);
    CHECK(sent == 64);
    CHECK(got == 64);
    CHECK(now > 0);
  }
}
