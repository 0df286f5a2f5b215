#include <doctest/doctest.h>

#include "eta/port/null_port.hpp"

TEST_SUITE("port") {
  TEST_CASE("null port reports NotSupported for every radio operation") {
    const eta::port::Radio radio = eta::port::null_radio();
    REQUIRE(radio.ops != nullptr);
    CHECK(radio.ops->init(radio.ctx) == eta::Status::NotSupported);
    const std::uint8_t frame[4] = {1, 2, 3, 4};
    CHECK(radio.ops->send(radio.ctx, eta::port::kBroadcastId, frame, sizeof frame) ==
          eta::port::error_code(eta::Status::NotSupported));
    std::uint8_t buf[32];
    eta::port::RxMeta meta{};
    CHECK(radio.ops->recv(radio.ctx, buf, sizeof buf, &meta) ==
          eta::port::error_code(eta::Status::NotSupported));
    CHECK(radio.ops->now_us(radio.ctx) == 0);
    const eta::port::RadioCaps caps = radio.ops->caps(radio.ctx);
    CHECK(caps.broadcast == 0);
  }
}
