// The serial radio port (eta/port/serial_link.hpp) and the firmware-in-the-loop messages
// (eta/port/sitl.hpp): COBS, the port contract through a two-line hub, damaged and overlong
// lines, a full transmitter, and the messages' encode/decode.
#include <doctest/doctest.h>

#include <cstring>

#include "eta/port/serial_link.hpp"
#include "eta/port/sitl.hpp"
#include "port_contract.hpp"

namespace {

using eta::port::SerialLink;

/// One direction of a serial line: a byte FIFO; `take` limits what write() accepts per call.
struct Pipe {
  std::uint8_t bytes[8192];
  std::size_t head = 0, count = 0;
  std::size_t take = sizeof bytes;
  std::size_t flip_at = ~std::size_t{0};  ///< the byte written at this index has a bit flipped
  std::size_t written = 0;
  void clear() {
    head = count = written = 0;
    take = sizeof bytes;
    flip_at = ~std::size_t{0};
  }
};
std::size_t pipe_write(void* ctx, const std::uint8_t* b, std::size_t len) {
  auto* p = static_cast<Pipe*>(ctx);
  std::size_t n = 0;
  while (n < len && n < p->take && p->count < sizeof p->bytes) {
    std::uint8_t v = b[n++];
    if (p->written++ == p->flip_at) v ^= 0x10;
    p->bytes[(p->head + p->count++) % sizeof p->bytes] = v;
  }
  return n;
}
std::size_t pipe_read(void* ctx, std::uint8_t* b, std::size_t cap) {
  auto* p = static_cast<Pipe*>(ctx);
  std::size_t n = 0;
  while (n < cap && p->count > 0) {
    b[n++] = p->bytes[p->head];
    p->head = (p->head + 1) % sizeof p->bytes;
    --p->count;
  }
  return n;
}

/// A serial line: the device writes `up` and reads `down`; the host end the reverse.
struct Line {
  Pipe up, down;
};
/// One end of a line: the pipe it writes, the pipe it reads.
struct DeviceEnd {
  Pipe* out;
  Pipe* in;
};
std::size_t end_write(void* ctx, const std::uint8_t* b, std::size_t len) { return pipe_write(static_cast<DeviceEnd*>(ctx)->out, b, len); }
std::size_t end_read(void* ctx, std::uint8_t* b, std::size_t cap) { return pipe_read(static_cast<DeviceEnd*>(ctx)->in, b, cap); }

/// Two robots on two lines and the medium between them (what eta_team --port m4 is, reduced
/// to routing): a frame packet from one device reaches the other if addressed to it or broadcast.
struct Hub {
  SerialLink* device[2];
  SerialLink* host[2];
  std::uint16_t id[2] = {10, 11};
  std::uint64_t clock = 0;
  Hub(SerialLink* d0, SerialLink* d1, SerialLink* h0, SerialLink* h1) : device{d0, d1}, host{h0, h1} {}
  void pump() {
    for (int i = 0; i < 2; ++i) {
      SerialLink::Packet p;
      while (host[i]->poll() && host[i]->control(p)) {
        if (p.type == SerialLink::kFrame && p.len >= SerialLink::kFrameOutHeader) {
          const std::uint16_t dest = eta::port::get_u16(p.body);
          if (dest == eta::port::kBroadcastId || dest == id[1 - i]) {
            std::uint8_t body[SerialLink::kMaxBody];
            const eta::port::RxMeta meta{id[i], -40, ++clock};
            const std::size_t n =
                SerialLink::frame_in_body(meta, p.body + SerialLink::kFrameOutHeader, p.len - SerialLink::kFrameOutHeader, body);
            CHECK(host[1 - i]->send_packet(SerialLink::kFrame, body, n) == eta::Status::Ok);
          }
        }
        host[i]->pop_control();
      }
    }
  }
};

// The links are large (a transmit ring, a frame queue): static, as on a robot.
Line g_lines[2];
DeviceEnd g_dev[2] = {{&g_lines[0].up, &g_lines[0].down}, {&g_lines[1].up, &g_lines[1].down}};
DeviceEnd g_host[2] = {{&g_lines[0].down, &g_lines[0].up}, {&g_lines[1].down, &g_lines[1].up}};
SerialLink g_d0({&end_write, &end_read, &g_dev[0]}, SerialLink::Role::Device);
SerialLink g_d1({&end_write, &end_read, &g_dev[1]}, SerialLink::Role::Device);
SerialLink g_h0({&end_write, &end_read, &g_host[0]}, SerialLink::Role::Host);
SerialLink g_h1({&end_write, &end_read, &g_host[1]}, SerialLink::Role::Host);

SerialLink* const g_links[] = {&g_d0, &g_d1, &g_h0, &g_h1};

void reset_all() {
  for (Line& l : g_lines) {
    l.up.clear();
    l.down.clear();
  }
  for (SerialLink* s : g_links) s->reset();
}

std::uint32_t next_random(std::uint32_t& x) {
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return x;
}

}  // namespace

TEST_SUITE("port") {
  TEST_CASE("COBS: every encoding is zero-free and decodes to the input, malformed input is refused") {
    static std::uint8_t in[700], enc[720], out[700];
    std::uint32_t x = 12345;
    const std::size_t lengths[] = {0, 1, 2, 253, 254, 255, 256, 508, 509, 600};
    for (std::size_t len : lengths) {
      for (int pattern = 0; pattern < 4; ++pattern) {
        for (std::size_t k = 0; k < len; ++k) {
          const std::uint32_t r = next_random(x);
          in[k] = pattern == 0 ? 0 : pattern == 1 ? static_cast<std::uint8_t>(r | 1u) : pattern == 2 ? static_cast<std::uint8_t>(r % 3)
                                                                                  : static_cast<std::uint8_t>(r);
        }
        const std::size_t n = eta::port::cobs_encode(in, len, enc, sizeof enc);
        REQUIRE(n > 0);
        CHECK(n <= eta::port::cobs_max_encoded(len));
        bool zero_free = true;
        for (std::size_t k = 0; k < n; ++k) zero_free = zero_free && enc[k] != 0;
        CHECK(zero_free);
        REQUIRE(eta::port::cobs_decode(enc, n, out, sizeof out) == static_cast<std::int32_t>(len));
        CHECK(std::memcmp(in, out, len) == 0);
      }
    }
    CHECK(eta::port::cobs_encode(in, 10, enc, 10) == 0);  // no room for the code bytes
    const std::uint8_t zero_inside[] = {3, 1, 0, 1};
    CHECK(eta::port::cobs_decode(zero_inside, sizeof zero_inside, out, sizeof out) == -1);
    const std::uint8_t past_end[] = {5, 1, 2};
    CHECK(eta::port::cobs_decode(past_end, sizeof past_end, out, sizeof out) == -1);
    const std::uint8_t fits_not[] = {4, 1, 2, 3};
    CHECK(eta::port::cobs_decode(fits_not, sizeof fits_not, out, 2) == -1);
  }

  TEST_CASE("serial port: the port contract through a medium on two serial lines") {
    reset_all();
    static Hub hub(&g_d0, &g_d1, &g_h0, &g_h1);
    eta::test::PortPair pair{g_d0.radio(), g_d1.radio()};
    pair.id_a = 10;
    pair.id_b = 11;
    pair.settle = [](void* h) { static_cast<Hub*>(h)->pump(); };
    pair.settle_ctx = &hub;
    eta::test::check_port_contract(pair);
    // What the medium said arrives as the frames' metadata.
    std::uint8_t frame[8] = {1, 2, 3, 4, 5, 6, 7, 8}, buf[eta::kMtu];
    REQUIRE(g_d1.radio().ops->send(g_d1.radio().ctx, 10, frame, sizeof frame) == 8);
    hub.pump();
    eta::port::RxMeta meta{};
    REQUIRE(g_d0.radio().ops->recv(g_d0.radio().ctx, buf, sizeof buf, &meta) == 8);
    CHECK(meta.sender == 11);
    CHECK(meta.rssi_dbm == -40);
    CHECK(meta.rx_time_us == hub.clock);
    CHECK(g_d0.stats().malformed() == 0);
    CHECK(g_h0.stats().malformed() == 0);
  }

  TEST_CASE("serial port: a flipped bit loses one packet, never delivers it, and an overlong run is skipped to the next delimiter") {
    reset_all();
    static std::uint8_t frame[eta::kMtu];
    for (std::size_t k = 0; k < sizeof frame; ++k) frame[k] = static_cast<std::uint8_t>(k * 7);
    std::uint8_t body[SerialLink::kFrameInHeader + eta::kMtu] = {};
    std::memcpy(body + SerialLink::kFrameInHeader, frame, sizeof frame);
    g_lines[0].down.flip_at = 5;  // inside the first packet
    REQUIRE(g_h0.send_packet(SerialLink::kFrame, body, sizeof body) == eta::Status::Ok);
    REQUIRE(g_h0.send_packet(SerialLink::kFrame, body, sizeof body) == eta::Status::Ok);
    std::uint8_t buf[eta::kMtu];
    const eta::port::Radio r = g_d0.radio();
    CHECK(r.ops->recv(r.ctx, buf, sizeof buf, nullptr) == static_cast<std::int32_t>(eta::kMtu));
    CHECK(std::memcmp(buf, frame, sizeof frame) == 0);
    CHECK(r.ops->recv(r.ctx, buf, sizeof buf, nullptr) == 0);
    CHECK(g_d0.stats().bad_crc + g_d0.stats().bad_cobs == 1);
    // No delimiter for longer than any packet: counted once, then the line recovers.
    static std::uint8_t run[SerialLink::kMaxEncoded + 40];
    std::memset(run, 0x55, sizeof run);
    REQUIRE(pipe_write(&g_lines[0].down, run, sizeof run) == sizeof run);
    const std::uint8_t zero = 0;
    REQUIRE(pipe_write(&g_lines[0].down, &zero, 1) == 1);
    REQUIRE(g_h0.send_packet(SerialLink::kFrame, body, sizeof body) == eta::Status::Ok);
    CHECK(r.ops->recv(r.ctx, buf, sizeof buf, nullptr) == static_cast<std::int32_t>(eta::kMtu));
    CHECK(g_d0.stats().oversize == 1);
    // A frame packet too short for its header, or longer than the MTU: refused and counted.
    REQUIRE(g_h0.send_packet(SerialLink::kFrame, body, 3) == eta::Status::Ok);
    static std::uint8_t long_body[SerialLink::kFrameInHeader + eta::kMtu + 1];
    REQUIRE(g_h0.send_packet(SerialLink::kFrame, long_body, sizeof long_body) == eta::Status::Ok);
    CHECK(r.ops->recv(r.ctx, buf, sizeof buf, nullptr) == 0);
    CHECK(g_d0.stats().bad_frame == 2);
  }

  TEST_CASE("serial port: a transmitter that takes nothing fills the ring, then Full, and the queue drains when it takes again") {
    reset_all();
    g_lines[0].up.take = 0;
    const std::uint8_t frame[eta::kMtu] = {9};
    const eta::port::Radio r = g_d0.radio();
    int sent = 0;
    std::int32_t last = 0;
    for (int k = 0; k < 1000; ++k) {
      last = r.ops->send(r.ctx, eta::port::kBroadcastId, frame, sizeof frame);
      if (last < 0) break;
      ++sent;
    }
    CHECK(last == eta::port::error_code(eta::Status::Full));
    // At least as many packets as the ring holds at their longest encoding (a frame packet: 5 bytes around the frame).
    CHECK(sent >= static_cast<int>(SerialLink::kTxBytes / (eta::port::cobs_max_encoded(eta::kMtu + 5) + 1)));
    CHECK(g_d0.stats().tx_full == 1);
    CHECK_FALSE(g_d0.tx_idle());
    g_lines[0].up.take = 7;  // a slow UART: a few bytes per poll
    for (int k = 0; k < 10000 && !g_d0.tx_idle(); ++k) (void)g_d0.poll();
    CHECK(g_d0.tx_idle());
    int arrived = 0;
    SerialLink::Packet p;
    while (g_h0.poll() && g_h0.control(p)) {
      arrived += p.type == SerialLink::kFrame && p.len == SerialLink::kFrameOutHeader + sizeof frame ? 1 : 0;
      g_h0.pop_control();
    }
    CHECK(arrived == sent);
  }

  TEST_CASE("sitl: messages decode to what was encoded, and a body one byte short or long is refused") {
    reset_all();
    namespace sitl = eta::port::sitl;
    static sitl::Done d;
    d.phase = 2;
    d.status = static_cast<std::int8_t>(eta::Status::Full);
    d.received = 17;
    d.instructions = 123456789012ull;
    d.next = {eta::Scalar(1.25), eta::Scalar(-3.5)};
    d.claim_count = 3;
    d.claims[0] = 4;
    d.claims[1] = 7;
    d.claims[2] = 200;
    d.telemetry.frames_sent = 99;
    d.telemetry.dropped[3] = 5;
    d.telemetry.overflow.targets_replaced = 8;
    d.telemetry.overflow.sensing_unshared = 3;
    d.info.status = eta::milp::MilpStatus::NodeLimitFeasible;
    d.info.objective = eta::Scalar(42.5);
    d.info.weights.alpha = -7;
    d.info.chosen_from = 513;
    d.info.resolved_alone = true;
    REQUIRE(sitl::send(g_h0, sitl::kDone, d) == eta::Status::Ok);
    SerialLink::Packet p;
    REQUIRE(g_d0.poll());
    REQUIRE(g_d0.control(p));
    CHECK(p.type == sitl::kDone);
    static sitl::Done e;
    REQUIRE(sitl::decode(p, e));
    CHECK(e.phase == 2);
    CHECK(e.status == d.status);
    CHECK(e.received == 17);
    CHECK(e.instructions == d.instructions);
    CHECK(e.next.x == d.next.x);
    CHECK(e.next.y == d.next.y);
    CHECK(e.claim_count == 3);
    CHECK(e.claims[2] == 200);
    CHECK(e.telemetry.frames_sent == 99);
    CHECK(e.telemetry.dropped[3] == 5);
    CHECK(e.telemetry.overflow.targets_replaced == 8);
    CHECK(e.telemetry.overflow.sensing_unshared == 3);
    CHECK(e.info.status == eta::milp::MilpStatus::NodeLimitFeasible);
    CHECK(e.info.objective == d.info.objective);
    CHECK(e.info.weights.alpha == -7);
    CHECK(e.info.chosen_from == 513);
    CHECK(e.info.resolved_alone);
    SerialLink::Packet shorter = p, longer = p;
    shorter.len -= 1;
    CHECK_FALSE(sitl::decode(shorter, e));
    static std::uint8_t extra[SerialLink::kMaxBody + 1];
    std::memcpy(extra, p.body, p.len);
    longer.body = extra;
    longer.len += 1;
    CHECK_FALSE(sitl::decode(longer, e));
    g_d0.pop_control();
    // Hello carries the settings and the configuration's fingerprint.
    sitl::Hello h;
    h.id = 7;
    h.settings.rounds = 3;
    h.settings.tuning.solver.max_nodes = 77;
    h.settings.budget.pivots = 1234;
    h.settings.budget.scorings = 567;
    h.settings.key.bytes[15] = 0xAB;
    h.inject = sitl::Inject::Hang;
    h.inject_step = 4;
    REQUIRE(sitl::send(g_h0, sitl::kHello, h) == eta::Status::Ok);
    REQUIRE(g_d0.poll());
    REQUIRE(g_d0.control(p));
    sitl::Hello g;
    REQUIRE(sitl::decode(p, g));
    CHECK(g.config == sitl::config_fingerprint());
    CHECK(g.id == 7);
    CHECK(g.settings.rounds == 3);
    CHECK(g.settings.tuning.solver.max_nodes == 77);
    CHECK(g.settings.budget.pivots == 1234);
    CHECK(g.settings.budget.scorings == 567);
    CHECK(g.settings.key.bytes[15] == 0xAB);
    CHECK(g.inject == sitl::Inject::Hang);
    CHECK(g.inject_step == 4);
    g_d0.pop_control();
  }
}
