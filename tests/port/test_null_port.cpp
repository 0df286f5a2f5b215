#include <doctest/doctest.h>

#include "eta/port/null_port.hpp"
#include "../support/test_bus.hpp"
#include "port_contract.hpp"

TEST_SUITE("port") {
  TEST_CASE("null port: the port contract, with every radio operation NotSupported") {
    const eta::port::Radio radio = eta::port::null_radio();
    REQUIRE(radio.ops != nullptr);
    CHECK(radio.ops->init(radio.ctx) == eta::Status::NotSupported);
    CHECK(radio.ops->now_us(radio.ctx) == 0);
    CHECK(radio.ops->caps(radio.ctx).broadcast == 0);
    eta::test::PortPair pair{radio, radio};
    pair.delivers = false;
    eta::test::check_port_contract(pair);
  }

  TEST_CASE("test bus: the port contract") {
    static eta::test::TestBus<2> bus;
    bus.place(0, 10, {0, 0}, 5);
    bus.place(1, 11, {1, 0}, 5);
    eta::test::PortPair pair{bus.radio(0), bus.radio(1)};
    pair.id_a = 10;
    pair.id_b = 11;
    eta::test::check_port_contract(pair);
  }
}
