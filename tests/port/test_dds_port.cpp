// The Cyclone DDS port, two participants in one process on the loopback-only configuration.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "eta/port/cyclonedds.hpp"
#include "port_contract.hpp"

namespace {

using eta::Status;
using eta::port::DdsPort;

constexpr std::uint32_t kDomain = 41;  ///< distinct from the team tests' domains

void sleep_1ms(void*) { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

/// Never leaves the machine: the shipped loopback configuration unless the caller chose one.
void loopback_only() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') setenv("CYCLONEDDS_URI", "file://" ETA_CYCLONEDDS_CONFIG, 1);
}

bool wait_matched(const DdsPort& a, const DdsPort& b) {
  for (int k = 0; k < 10000; ++k) {
    if (eta::port::cyclonedds_matched(a) >= 1 && eta::port::cyclonedds_matched(b) >= 1) return true;
    sleep_1ms(nullptr);
  }
  return false;
}

}  // namespace

TEST_SUITE("port") {
  TEST_CASE("dds port: the port contract over Cyclone DDS on loopback") {
    loopback_only();
    static DdsPort a, b;
    a.self_id = 1;
    b.self_id = 2;
    a.domain_id = b.domain_id = kDomain;
    REQUIRE(eta::port::cyclonedds_ops().init(&a) == Status::Ok);
    REQUIRE(eta::port::cyclonedds_ops().init(&b) == Status::Ok);
    REQUIRE(wait_matched(a, b));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // best effort: settle after matching
    eta::test::PortPair pair{eta::port::dds_radio(a), eta::port::dds_radio(b)};
    pair.id_a = 1;
    pair.id_b = 2;
    pair.settle = &sleep_1ms;
    // No init in the contract run: re-creating a participant would need a new discovery.
    eta::port::RadioOps no_init = eta::port::cyclonedds_ops();
    no_init.init = nullptr;
    pair.a.ops = &no_init;
    pair.b.ops = &no_init;
    eta::test::check_port_contract(pair);
    CHECK(b.stats.rx_other_dest >= 1);  // the unicast to an absent id reached b's reader and was skipped
    CHECK(b.stats.rx_oversize == 1);
    CHECK(a.stats.tx_samples >= 4);
    // A robot never reads its own frames.
    std::uint8_t frame[8] = {7, 7, 7, 7, 7, 7, 7, 7}, buf[16];
    REQUIRE(eta::port::cyclonedds_ops().send(&a, eta::port::kBroadcastId, frame, sizeof frame) == 8);
    eta::port::RxMeta meta{};
    std::int32_t got = 0;
    for (int k = 0; k < 200 && got == 0; ++k, sleep_1ms(nullptr)) got = eta::port::cyclonedds_ops().recv(&b, buf, sizeof buf, &meta);
    CHECK(got == 8);
    for (int k = 0; k < 50; ++k, sleep_1ms(nullptr)) CHECK(eta::port::cyclonedds_ops().recv(&a, buf, sizeof buf, &meta) == 0);
    eta::port::cyclonedds_close(a);
    eta::port::cyclonedds_close(b);
    eta::port::cyclonedds_close(b);  // idempotent
    CHECK(eta::port::cyclonedds_ops().send(&a, 2, frame, 4) == eta::port::error_code(Status::Unavailable));
    CHECK(eta::port::cyclonedds_ops().recv(&b, buf, sizeof buf, nullptr) == eta::port::error_code(Status::Unavailable));
    CHECK(eta::port::cyclonedds_matched(a) < 0);
  }

  TEST_CASE("dds port: a bad domain id gets Unavailable and no entities") {
    loopback_only();
    static DdsPort p;
    p.self_id = 3;
    p.domain_id = 0xFFFFFFF0u;  // beyond any domain Cyclone DDS accepts
    CHECK(eta::port::cyclonedds_ops().init(&p) == Status::Unavailable);
    CHECK(p.stats.last_error < 0);
    CHECK(p.participant == 0);
    CHECK(p.writer == 0);
    p.domain_id = 0;
    p.self_id = eta::port::kBroadcastId;
    CHECK(eta::port::cyclonedds_ops().init(&p) == Status::InvalidArgument);
  }
}
