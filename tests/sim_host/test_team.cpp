// The pieces of a team run as processes: the phase radio (hold, sort, range gate), node logs,
// and scoring a team from its logs with the simulator's ground truth.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "small_scenario.hpp"
#include "eta/sim/simulator.hpp"
#include "eta/sim/team.hpp"
#include "eta/sim/truth.hpp"
#include "eta/wire/codec.hpp"

using namespace eta::sim;

namespace {

/// A port whose receive queue the test fills.
struct FakePort {
  struct Frame {
    std::uint16_t sender;
    std::vector<std::uint8_t> bytes;
    std::uint64_t rx_us = 1;  ///< when the port received it
  };
  std::deque<Frame> queue;
  std::vector<std::vector<std::uint8_t>> sent;
  static const eta::port::RadioOps& ops() {
    static const eta::port::RadioOps t{
        nullptr,
        [](void* c, std::uint16_t, const std::uint8_t* f, std::size_t n) {
          static_cast<FakePort*>(c)->sent.emplace_back(f, f + n);
          return static_cast<std::int32_t>(n);
        },
        [](void* c, std::uint8_t* buf, std::size_t cap, eta::port::RxMeta* meta) -> std::int32_t {
          auto* p = static_cast<FakePort*>(c);
          if (p->queue.empty()) return 0;
          Frame f = p->queue.front();
          p->queue.pop_front();
          if (f.bytes.size() > cap) return eta::port::error_code(eta::Status::NoBufs);
          for (std::size_t k = 0; k < f.bytes.size(); ++k) buf[k] = f.bytes[k];
          if (meta != nullptr) *meta = eta::port::RxMeta{f.sender, 0, f.rx_us};
          return static_cast<std::int32_t>(f.bytes.size());
        },
        [](void*) { return std::uint64_t{42}; },
        [](void*) { return eta::port::RadioCaps{0, 1}; }};
    return t;
  }
  eta::port::Radio radio() { return eta::port::Radio{&ops(), this}; }
};

std::vector<std::uint8_t> state_frame(std::uint16_t sender, std::uint16_t seq, std::uint16_t round, float x, float y, float comm) {
  std::uint8_t buf[64];
  eta::wire::FrameWriter w(buf, sizeof buf);
  w.begin(eta::wire::Header{eta::wire::kVersion, eta::wire::MsgType::State, sender, seq, round});
  REQUIRE(w.put_state(eta::wire::StateMsg{eta::wire::Pt{x, y}, 1.0f, 1.0f, comm}));
  const std::size_t n = w.finish();
  return std::vector<std::uint8_t>(buf, buf + n);
}

std::vector<std::uint8_t> obs_frame(std::uint16_t sender, std::uint16_t seq, std::uint16_t round, std::uint8_t target) {
  std::uint8_t buf[64];
  eta::wire::FrameWriter w(buf, sizeof buf);
  w.begin(eta::wire::Header{eta::wire::kVersion, eta::wire::MsgType::Observation, sender, seq, round});
  REQUIRE(w.begin_list());
  eta::wire::ObsItem it;
  it.kind = eta::wire::ObsItem::Target;
  it.id = target;
  it.a = eta::wire::Pt{1.0f, 1.0f};
  REQUIRE(w.put_obs(it));
  const std::size_t n = w.finish();
  return std::vector<std::uint8_t>(buf, buf + n);
}

/// Everything the planner side can read now: (sender, sequence number) in order.
std::vector<std::pair<int, int>> drain(PhaseRadio& r) {
  std::vector<std::pair<int, int>> out;
  std::uint8_t buf[256];
  eta::port::RxMeta meta{};
  const eta::port::Radio rr = r.radio();
  for (;;) {
    const std::int32_t n = rr.ops->recv(rr.ctx, buf, sizeof buf, &meta);
    if (n <= 0) break;
    eta::wire::FrameView f;
    REQUIRE(eta::wire::parse_frame(buf, static_cast<std::size_t>(n), f) == eta::wire::Drop::None);
    CHECK(f.header.sender == meta.sender);
    out.emplace_back(meta.sender, f.header.seq);
  }
  return out;
}

const char* const kSmall = eta::test::kSmallScenario;

/// The node logs a team would write for the simulator's run `sim` (sensing from the truth).
std::vector<NodeLog> logs_of(const Scenario& s, const MethodResult& sim) {
  std::vector<NodeLog> logs(s.robots.size());
  Truth tr(s);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    logs[i].id = s.robots[i].id;
    logs[i].method = "intdirtgt";
    logs[i].complete = true;
  }
  for (const StepRecord& st : sim.steps) {
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      NodeStep ns;
      ns.step = st.step;
      ns.before = st.before[i];
      ns.after = st.after[i];
      tr.pos[i] = st.before[i];
      for (std::size_t k = 0; k < s.targets.size(); ++k) {
        if (tr.senses(i, s.targets[k], st.step)) ns.sensed.push_back(static_cast<int>(k));
      }
      logs[i].steps.push_back(ns);
    }
  }
  return logs;
}

}  // namespace

TEST_SUITE("sim") {
  TEST_CASE("phase radio: frames wait for the boundary after their arrival and come sorted by sender") {
    FakePort port;
    PhaseRadio r(port.radio(), false);
    r.begin_period(3, 0, 0, 3);
    port.queue.push_back({5, state_frame(5, 1, 3, 1, 0, 3)});
    port.queue.push_back({2, state_frame(2, 7, 3, 1, 1, 3)});
    r.poll();
    port.queue.push_back({5, obs_frame(5, 2, 3, 1)});
    port.queue.push_back({2, obs_frame(2, 8, 3, 1)});
    CHECK(drain(r).empty());  // nothing before the boundary
    r.release(100);
    const std::vector<std::pair<int, int>> want = {{2, 7}, {2, 8}, {5, 1}, {5, 2}};
    CHECK(drain(r) == want);
    CHECK(r.stats().received == 4);
    CHECK(r.stats().delivered == 4);
    CHECK(drain(r).empty());
    // A frame received after the boundary waits for the next one, even if read before it.
    port.queue.push_back({2, obs_frame(2, 9, 3, 1), 150});
    port.queue.push_back({5, obs_frame(5, 3, 3, 1), 90});
    r.release(100);
    const std::vector<std::pair<int, int>> on_time = {{5, 3}};
    CHECK(drain(r) == on_time);
    r.release(200);
    const std::vector<std::pair<int, int>> late = {{2, 9}};
    CHECK(drain(r) == late);
    // Sending passes straight through and records the longest frame.
    const eta::port::Radio rr = r.radio();
    const std::uint8_t f[9] = {};
    CHECK(rr.ops->send(rr.ctx, 4, f, sizeof f) == 9);
    CHECK(port.sent.size() == 1);
    CHECK(r.stats().max_sent == 9);
    CHECK(rr.ops->now_us(rr.ctx) == 42);
  }

  TEST_CASE("phase radio: the range gate keeps the robots within min(comm) by this period's State") {
    FakePort port;
    PhaseRadio r(port.radio(), true);
    r.begin_period(4, 0, 0, 3);
    port.queue.push_back({1, state_frame(1, 1, 4, 2.0f, 0, 5)});     // 2 m, range min(3, 5) = 3: heard
    port.queue.push_back({2, state_frame(2, 1, 4, 2.0f, 2.0f, 2)});  // 2.83 m, range 2: not heard
    port.queue.push_back({3, state_frame(3, 1, 3, 0.5f, 0, 5)});     // last period's State: position unknown
    port.queue.push_back({4, obs_frame(4, 1, 4, 1)});                // no State at all
    port.queue.push_back({1, obs_frame(1, 2, 4, 1)});
    port.queue.push_back({2, obs_frame(2, 2, 4, 1)});
    r.release(100);
    const std::vector<std::pair<int, int>> want = {{1, 1}, {1, 2}};
    CHECK(drain(r) == want);
    CHECK(r.stats().out_of_range == 2);
    CHECK(r.stats().no_state == 2);
    // Positions are per period: in the next one, sender 1 must report again.
    r.begin_period(5, 0, 0, 3);
    port.queue.push_back({1, obs_frame(1, 3, 5, 1)});
    r.release(100);
    CHECK(drain(r).empty());
    CHECK(r.stats().no_state == 3);
    // A buffer too small for the frame: NoBufs, as the contract says.
    port.queue.push_back({1, state_frame(1, 4, 5, 1, 0, 5)});
    r.release(100);
    std::uint8_t tiny[4];
    const eta::port::Radio rr = r.radio();
    CHECK(rr.ops->recv(rr.ctx, tiny, sizeof tiny, nullptr) == eta::port::error_code(eta::Status::NoBufs));
  }

  TEST_CASE("phase radio: a flood of frames is bounded, dropped and counted") {
    FakePort port;
    PhaseRadio r(port.radio(), false);
    r.begin_period(1, 0, 0, 3);
    const std::vector<std::uint8_t> f = obs_frame(2, 1, 1, 1);
    for (std::size_t k = 0; k < PhaseRadio::kMaxHeld + 10; ++k) port.queue.push_back({2, f});
    r.poll();
    CHECK(r.stats().received == PhaseRadio::kMaxHeld + 10);
    CHECK(r.stats().overflow == 10);
    r.release(100);
    CHECK(drain(r).size() == PhaseRadio::kMaxHeld);
  }

  TEST_CASE("phase radio, lock step: each sender's counted frames and no more, gated by the true positions") {
    FakePort port;
    PhaseRadio r(port.radio(), true);
    r.set_links(eta::sim::LossModel{}, 1, 0);
    r.begin_period(2, 0, 0, 3);
    // Sender 1's State says 2.9 m (in range), its true position is 3.1 m (out of range).
    port.queue.push_back({1, state_frame(1, 1, 2, 2.9f, 0, 5)});
    port.queue.push_back({2, state_frame(2, 1, 2, 1.0f, 0, 5)});
    port.queue.push_back({2, obs_frame(2, 2, 2, 1)});
    port.queue.push_back({2, obs_frame(2, 3, 2, 1)});  // the next phase's: not counted yet
    const std::vector<PhaseRadio::Position> exact = {{1, 3.1, 0, 5}, {2, 1.0, 0, 5}};
    PhaseRadio::Counts sent{{1, 1}, {2, 2}};
    CHECK(r.release_counts(PhaseRadio::Counts{{1, 1}, {2, 5}}, exact) == false);  // sender 2's frames not all here
    REQUIRE(r.release_counts(sent, exact));
    const std::vector<std::pair<int, int>> want = {{2, 1}, {2, 2}};
    CHECK(drain(r) == want);
    CHECK(r.stats().out_of_range == 1);
    sent[2] = 3;
    REQUIRE(r.release_counts(sent, exact));
    const std::vector<std::pair<int, int>> next = {{2, 3}};
    CHECK(drain(r) == next);
  }

  TEST_CASE("phase radio: the link models drop, corrupt and repeat the frames the simulator's medium does") {
    eta::sim::LossModel m;
    m.bernoulli = 0.3;
    m.dup = 0.2;
    m.corrupt = 0.1;
    FakePort port;
    PhaseRadio r(port.radio(), false);
    r.set_links(m, 7, 4);
    r.begin_period(1, 0, 0, 3);
    std::size_t want = 0, lost = 0, dup = 0, corrupt = 0;
    for (std::uint16_t n = 0; n < 200; ++n) {
      const auto f = obs_frame(9, n, 1, 1);
      port.queue.push_back({9, f});
      bool bad = false;
      const eta::sim::LinkFate fate = eta::sim::link_fate(m, 7, 9, 4, n, f.size(), false, 0, bad);
      if (fate.lost) {
        ++lost;
        continue;
      }
      want += fate.twice ? 2 : 1;
      dup += fate.twice ? 1 : 0;
      corrupt += fate.corrupt_bit >= 0 ? 1 : 0;
    }
    r.release(100);
    CHECK(r.stats().lost == lost);
    CHECK(r.stats().duplicated == dup);
    CHECK(r.stats().corrupted == corrupt);
    CHECK(lost > 40);  // about 30% of 200
    CHECK(lost < 80);
    std::size_t got = 0;
    std::uint8_t buf[256];
    const eta::port::Radio rr = r.radio();
    while (rr.ops->recv(rr.ctx, buf, sizeof buf, nullptr) > 0) ++got;
    CHECK(got == want);
    CHECK(eta::sim::link_models_supported(m).empty());
    m.delay = 0.1;
    CHECK_FALSE(eta::sim::link_models_supported(m).empty());
  }

  TEST_CASE("node logs: exact round trip, and malformed logs refused with the line") {
    NodeLog log;
    log.id = 7;
    log.method = "intdir";
    NodeStep s1;
    s1.step = 1;
    s1.before = Point2d{0.1, 1.0 / 3.0};
    s1.after = Point2d{std::nextafter(2.0, 3.0), -0.0};
    s1.blocked = true;
    s1.violations = 0;
    s1.plan_us = 1234.5678;
    s1.deadline_misses = 2;
    s1.sensed = {0, 3};
    s1.claims = {5};
    s1.frames_in = 17;
    s1.unsolved = 2;
    s1.last_status = "capacity_exceeded";
    NodeStep s2 = s1;
    s2.step = 2;
    s2.sensed.clear();
    s2.claims.clear();
    log.frames_sent = 12;
    log.bytes_sent = 345;
    log.max_frame = 32;
    log.dropped[6] = 3;
    log.out_of_range = 9;
    log.overflow = 4;
    std::string text = format_node_header(7, "intdir", 2, 1) + format_node_step(s1) + format_node_step(s2) + format_node_footer(log);
    NodeLog back;
    REQUIRE(parse_node_log(text, back) == "");
    CHECK(back.complete);
    CHECK(back.id == 7);
    CHECK(back.method == "intdir");
    REQUIRE(back.steps.size() == 2);
    CHECK(std::memcmp(&back.steps[0].before, &s1.before, sizeof(Point2d)) == 0);
    CHECK(std::memcmp(&back.steps[0].after, &s1.after, sizeof(Point2d)) == 0);
    CHECK(back.steps[0].plan_us == s1.plan_us);
    CHECK(back.steps[0].blocked);
    CHECK(back.steps[0].deadline_misses == 2);
    CHECK(back.steps[0].sensed == s1.sensed);
    CHECK(back.steps[0].claims == s1.claims);
    CHECK(back.steps[0].frames_in == 17);
    CHECK(back.steps[0].unsolved == 2);
    CHECK(back.steps[0].last_status == "capacity_exceeded");
    CHECK(back.steps[1].sensed.empty());
    CHECK(back.frames_sent == 12);
    CHECK(back.bytes_sent == 345);
    CHECK(back.max_frame == 32);
    CHECK(back.dropped[6] == 3);
    CHECK(back.out_of_range == 9);
    CHECK(back.overflow == 4);
    // A log cut short is parsed but not complete.
    NodeLog cut;
    CHECK(parse_node_log(format_node_header(7, "intdir", 2, 1) + format_node_step(s1), cut) == "");
    CHECK_FALSE(cut.complete);
    // Malformed logs: the line and what is wrong.
    const std::string head = format_node_header(7, "intdir", 2, 1);
    CHECK(parse_node_log("", cut) == "empty log");
    CHECK(parse_node_log("eta_node_log 2 id 7 method intdir steps 2 rounds 1\n", cut).rfind("line 1: expected", 0) == 0);
    CHECK(parse_node_log(head + format_node_step(s2), cut) == "line 2: steps out of order");
    CHECK(parse_node_log(head + "step 1 before nan 0 after 0 0\n", cut) == "line 2: malformed step record");
    std::string bad = format_node_step(s1);
    bad.replace(bad.find("sensed 2"), 8, "sensed 5");  // claims more items than it has
    CHECK(parse_node_log(head + bad, cut) == "line 2: malformed step record");
    CHECK(parse_node_log(head + "frobnicate 1\n", cut) == "line 2: unknown record");
    CHECK(parse_node_log(head + "end\nstep 1\n", cut) == "line 3: text after 'end'");
    CHECK(parse_node_log(head + "telemetry frames_sent 1\n", cut) == "line 2: malformed telemetry record");
  }

  TEST_CASE("team: a team scored from its nodes' logs is the simulator's run, and one ulp apart is a difference") {
    Scenario s;
    REQUIRE(parse_scenario(kSmall, s) == "");
    SimOptions o;
    o.steps = 3;
    MethodResult sim;
    REQUIRE(run_method(s, Method::IntDirTgt, o, sim) == "");
    std::vector<NodeLog> logs = logs_of(s, sim);
    MethodResult team;
    REQUIRE(assemble_team(s, Method::IntDirTgt, o, logs, team) == "");
    CHECK(compare_allocation(s, team, sim) == "");
    for (std::size_t k = 0; k < sim.steps.size(); ++k) {
      CHECK(team.steps[k].covered == sim.steps[k].covered);
      CHECK(team.steps[k].known == sim.steps[k].known);
      CHECK(team.steps[k].objective == sim.steps[k].objective);
      CHECK(team.steps[k].connected == sim.steps[k].connected);
      CHECK(team.steps[k].explored.size() == sim.steps[k].explored.size());
    }
    // One robot one ulp elsewhere after step 2.
    MethodResult moved = team;
    moved.steps[1].after[2].x = std::nextafter(moved.steps[1].after[2].x, 100.0);
    CHECK(compare_allocation(s, moved, sim).find("step 2 robot 2") != std::string::npos);
    CHECK(team.warnings.empty());
    // A node whose solve found no answer: the step is marked and warned about.
    std::vector<NodeLog> failed = logs;
    failed[1].steps[1].unsolved = 1;
    failed[1].steps[1].last_status = "capacity_exceeded";
    MethodResult marked;
    REQUIRE(assemble_team(s, Method::IntDirTgt, o, failed, marked) == "");
    CHECK(marked.steps[1].unsolved == 1);
    CHECK(marked.steps[0].unsolved == 0);
    REQUIRE(marked.warnings.size() == 1);
    CHECK(marked.warnings[0].find("step 2 robot 1") != std::string::npos);
    CHECK(marked.warnings[0].find("capacity_exceeded") != std::string::npos);
    // Logs that do not make a team.
    std::vector<NodeLog> missing(logs.begin(), logs.begin() + 2);
    CHECK(assemble_team(s, Method::IntDirTgt, o, missing, team) == "no log of robot 2");
    std::vector<NodeLog> twice = logs;
    twice[2] = logs[1];
    CHECK(assemble_team(s, Method::IntDirTgt, o, twice, team) == "two logs of robot 1");
    std::vector<NodeLog> stranger = logs;
    stranger[0].id = 99;
    CHECK(assemble_team(s, Method::IntDirTgt, o, stranger, team) == "a log of robot 99, which the scenario does not have");
    std::vector<NodeLog> short_log = logs;
    short_log[1].steps.pop_back();
    CHECK(assemble_team(s, Method::IntDirTgt, o, short_log, team) == "robot 1 logged 2 of 3 periods");
    std::vector<NodeLog> bad_index = logs;
    bad_index[0].steps[0].sensed.push_back(17);
    CHECK(assemble_team(s, Method::IntDirTgt, o, bad_index, team) == "robot 0: bad target index");
  }
}
