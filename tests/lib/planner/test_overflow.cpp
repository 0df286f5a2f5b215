// Every store of the planner that a busy world can fill (known targets, obstacles, explored
// rectangles, peers, the period's own sensing) answers with its policy and a count, never with
// an assert: the test main fails any case in which an eta assert fired. On the version before
// this suite, learning a 17th target trapped in FixedVector::push_back.
#include <doctest/doctest.h>

#include <initializer_list>

#include "eta/model/geometry.hpp"
#include "eta/planner/planner.hpp"
#include "../../support/planner_fixture.hpp"
#include "../../support/test_bus.hpp"
#include "../../support/test_profile.hpp"

using T = eta::Scalar;
using Pt = eta::model::Point<T>;
using Rc = eta::model::Rect<T>;
using Robot = eta::model::Robot<T>;
using Target = eta::model::Target<T>;
using eta::planner::Mode;

namespace {

constexpr std::size_t kTeam = eta::test::kSharedPlanners;  // 3
auto& g_team = eta::test::g_shared_planners;
eta::test::TestBus<kTeam> g_net;
eta::model::PathWorkspace<T> g_reach;

const Rc kWide{{0, 0}, {40, 40}};
constexpr T kPeriod = 2;

/// The geometry below puts up to 3x each capacity into a 40 x 40 m box with 8-bit target ids:
/// meaningful up to capacities of 64 (the largest configuration, host-max, holds 255 of each:
/// every target id fits its store, and these cases say so and return).
constexpr bool kFillable = eta::kMaxTargets <= 64 && eta::kMaxObstacles <= 64 && eta::kMaxRobots <= 64 && eta::kMaxExplored <= 64;
#define ETA_REQUIRE_FILLABLE()                                                          \
  do {                                                                                 \
    if (!kFillable) {                                                                  \
      MESSAGE("capacities over 64: this world cannot fill the stores (host-max)");    \
      return;                                                                          \
    }                                                                                  \
  } while (false)

T dist2(const Pt& a, const Pt& b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

void start_one(std::size_t i, const Robot& r, Mode mode = Mode::IntentionsDirectivesTargets) {
  std::uint8_t drain[eta::wire::kMaxFrameBytes];
  eta::port::RxMeta meta{};
  while (g_net.pending(i) > 0) (void)g_net.radio(i).ops->recv(g_net.radio(i).ctx, drain, sizeof drain, &meta);
  g_net.place(i, r.id, eta::model::Point<float>{static_cast<float>(r.pos.x), static_cast<float>(r.pos.y)},
              static_cast<float>(r.comm));
  eta::planner::PlannerSettings s;
  s.mode = mode;
  REQUIRE(g_team[i].init(g_net.radio(i), s) == eta::Status::Ok);
}

/// A State frame of robot `id` at `at`, for planner 0's inbox.
std::size_t state_frame(std::uint8_t* buf, std::uint16_t id, std::uint16_t seq, std::uint16_t round, Pt at) {
  eta::wire::FrameWriter w(buf, eta::kMtu);
  w.begin(eta::wire::Header{eta::wire::kVersion, eta::wire::MsgType::State, id, seq, round});
  REQUIRE(w.put_state(eta::wire::StateMsg{{static_cast<float>(at.x), static_cast<float>(at.y)}, 1, 1, 30}));
  return w.finish();
}

}  // namespace

TEST_SUITE("planner overflow") {
  TEST_CASE("a robot that sees more targets than its store keeps the nearest, counts the rest and plans") {
    ETA_REQUIRE_FILLABLE();
    const Robot me{0, {20, 20}, 1, 30, 30};  // senses the whole box
    start_one(0, me);
    REQUIRE(g_team[0].begin_period(1, me, kWide, kPeriod) == eta::Status::Ok);
    constexpr std::size_t kSeen = 3 * eta::kMaxTargets;
    std::size_t full = 0;
    for (std::size_t k = 0; k < kSeen; ++k) {
      // Farther and farther, alternating sides: the nearest kMaxTargets are not the first ones.
      const T d = T(0.5) + T(0.3) * static_cast<T>(kSeen - k);
      const Pt at{me.pos.x + (k % 2 ? d : -d), me.pos.y + T(0.1) * static_cast<T>(k % 3)};
      const eta::Status st = g_team[0].observe_target(Target{static_cast<std::uint8_t>(k), at, 1});
      CHECK((st == eta::Status::Ok || st == eta::Status::Full));
      full += st == eta::Status::Full ? 1 : 0;
    }
    const auto& o = g_team[0].telemetry().overflow;
    REQUIRE(g_team[0].targets().size() == eta::kMaxTargets);
    CHECK(o.targets_replaced + o.targets_dropped == kSeen - eta::kMaxTargets);
    CHECK(o.targets_dropped == full);
    CHECK(o.sensing_unshared == kSeen - eta::kMaxTargets);
    // The targets kept are the nearest: ids kSeen - kMaxTargets .. kSeen - 1.
    for (const auto& k : g_team[0].targets()) CHECK(k.target.id >= kSeen - eta::kMaxTargets);
    // A target seen again updates its entry, without a count.
    const auto before = o.targets_replaced + o.targets_dropped;
    CHECK(g_team[0].observe_target(Target{static_cast<std::uint8_t>(kSeen - 1), {21, 20}, 1}) == eta::Status::Ok);
    CHECK(o.targets_replaced + o.targets_dropped == before);
    CHECK(g_team[0].share() == eta::Status::Ok);
    (void)g_team[0].receive();
    CHECK(g_team[0].plan() == eta::Status::Ok);
    CHECK(kWide.contains(g_team[0].next_position()));
  }

  TEST_CASE("targets learned over the periods: the stalest is replaced first") {
    ETA_REQUIRE_FILLABLE();
    const Robot me{0, {20, 20}, 1, 30, 30};
    start_one(0, me);
    for (std::uint16_t round = 1; round <= 3; ++round) {
      REQUIRE(g_team[0].begin_period(round, me, kWide, kPeriod) == eta::Status::Ok);
      for (std::size_t k = 0; k < eta::kMaxTargets; ++k) {
        const auto id = static_cast<std::uint8_t>((round - 1) * eta::kMaxTargets + k);
        // Later rounds' targets are farther: only staleness can make room for them.
        CHECK(g_team[0].observe_target(Target{id, {T(20) + T(3) * T(round), T(20) + T(0.1) * T(k)}, 1}) == eta::Status::Ok);
      }
      for (const auto& k : g_team[0].targets()) CHECK(k.round == round);
    }
    CHECK(g_team[0].telemetry().overflow.targets_replaced == 2 * eta::kMaxTargets);
    CHECK(g_team[0].telemetry().overflow.targets_dropped == 0);
  }

  TEST_CASE("more obstacles than the store: the nearest are kept and the plan avoids them") {
    ETA_REQUIRE_FILLABLE();
    const Robot me{0, {20, 20}, 1, 30, 30};
    start_one(0, me);
    REQUIRE(g_team[0].begin_period(1, me, kWide, kPeriod) == eta::Status::Ok);
    constexpr std::size_t kMany = 2 * eta::kMaxObstacles + 3;
    for (std::size_t k = 0; k < kMany; ++k) {
      // A ring of 1 x 1 obstacles, the far ones first.
      const T r = T(2) + T(0.45) * static_cast<T>(kMany - k);
      const T x = k % 2 ? me.pos.x + r : me.pos.x - r - T(0.8);
      const Rc o{{x, T(19.5)}, {x + T(0.8), T(20.5)}};
      const eta::Status st = g_team[0].observe_obstacle(o);
      CHECK((st == eta::Status::Ok || st == eta::Status::Full));
    }
    const auto& o = g_team[0].telemetry().overflow;
    REQUIRE(g_team[0].obstacles().size() == eta::kMaxObstacles);
    CHECK(o.obstacles_replaced + o.obstacles_dropped == kMany - eta::kMaxObstacles);
    CHECK(o.sensing_unshared == kMany - eta::kMaxObstacles);
    for (const Rc& r : g_team[0].obstacles()) {  // the nearest kMaxObstacles
      const T d = r.lo.x > me.pos.x ? r.lo.x - me.pos.x : me.pos.x - r.hi.x;
      CHECK(d <= T(2) + T(0.45) * static_cast<T>(eta::kMaxObstacles) + T(0.01));
    }
    CHECK(g_team[0].share() == eta::Status::Ok);
    CHECK(g_team[0].plan() == eta::Status::Ok);
    const Pt p = g_team[0].next_position();
    CHECK(eta::model::reachable(me.pos, p, me.speed * kPeriod, kWide, g_team[0].obstacles(), g_reach));
  }

  TEST_CASE("explored rectangles past the store are counted, not asserted") {
    ETA_REQUIRE_FILLABLE();
    const Robot me{0, {20, 20}, 1, 1, 4};
    start_one(0, me);
    REQUIRE(g_team[0].begin_period(1, me, kWide, kPeriod) == eta::Status::Ok);
    for (int k = 0; k < 4 * static_cast<int>(eta::kMaxExplored); ++k) {
      const T x = T(1) + T(2.5) * static_cast<T>(k % 12), y = T(1) + T(2.5) * static_cast<T>(k / 12);
      const eta::Status st = g_team[0].observe_explored(Rc{{x, y}, {x + 1, y + 1}});
      CHECK((st == eta::Status::Ok || st == eta::Status::Full));
    }
    CHECK(g_team[0].explored().size() == eta::kMaxExplored);
    CHECK(g_team[0].telemetry().overflow.explored_dropped > 0);
    CHECK(g_team[0].plan() == eta::Status::Ok);
  }

  TEST_CASE("more robots in range than the peer table: the nearest are kept, the k closest are the neighbours") {
    ETA_REQUIRE_FILLABLE();
    const Robot me{0, {20, 20}, 1, 1, 30};
    start_one(0, me);
    REQUIRE(g_team[0].begin_period(7, me, kWide, kPeriod) == eta::Status::Ok);
    constexpr std::uint16_t kCrowd = 3 * eta::kMaxRobots;
    std::uint8_t frame[eta::wire::kMaxFrameBytes];
    // Senders arrive farthest first: every new one is nearer than all held so far.
    for (std::uint16_t q = 0; q < kCrowd; ++q) {
      const T d = T(1) + T(0.4) * static_cast<T>(kCrowd - q);
      const Pt at{me.pos.x + d * (q % 2 ? T(0.6) : T(-0.6)), me.pos.y + d * T(0.8)};
      const std::size_t n = state_frame(frame, static_cast<std::uint16_t>(100 + q), 1, 7, at);
      REQUIRE(g_net.inject(0, frame, n));
      if (g_net.pending(0) > 48) (void)g_team[0].receive();
    }
    (void)g_team[0].receive();
    const auto& tel = g_team[0].telemetry();
    CHECK(tel.frames_received == kCrowd);
    CHECK(tel.overflow.peers_replaced == kCrowd - eta::kMaxRobots);
    CHECK(tel.overflow.peers_dropped == 0);
    // A sender farther than every peer held finds no slot: dropped and counted.
    const std::size_t n = state_frame(frame, 999, 1, 7, Pt{me.pos.x + 15, me.pos.y + 15});
    REQUIRE(g_net.inject(0, frame, n));
    CHECK(g_team[0].receive() == 0);
    CHECK(tel.overflow.peers_dropped == 1);
    CHECK(tel.dropped[static_cast<std::size_t>(eta::wire::Drop::Overflow)] == 1);
    CHECK(g_team[0].plan() == eta::Status::Ok);
    // The neighbours are the k nearest of the crowd: the last senders.
    REQUIRE(g_team[0].neighbours().size() == eta::kMaxNeighbours);
    for (std::uint16_t id : g_team[0].neighbours()) CHECK(id >= 100 + kCrowd - eta::kMaxNeighbours);
  }

  TEST_CASE("world stress: a team in a world past every capacity plans every period in every mode") {
    ETA_REQUIRE_FILLABLE();
    // 3 robots close together (each hears the others), 3 x kMaxTargets targets moving through
    // the box, 2 x kMaxObstacles obstacles, explored squares past the store; 12 periods.
    constexpr std::size_t kTargets = 3 * eta::kMaxTargets, kObstacles = 2 * eta::kMaxObstacles;
    Rc obstacles[kObstacles];
    for (std::size_t k = 0; k < kObstacles; ++k) {
      const T x = T(2) + T(4.5) * static_cast<T>(k % 8), y = T(3) + T(4.5) * static_cast<T>(k / 8);
      obstacles[k] = Rc{{x, y}, {x + T(1.2), y + T(1.2)}};
    }
    for (Mode mode : {Mode::Intentions, Mode::Directives, Mode::IntentionsDirectives, Mode::IntentionsDirectivesTargets}) {
      CAPTURE(eta::planner::to_string(mode));
      Robot robots[kTeam];
      for (std::size_t i = 0; i < kTeam; ++i) {
        robots[i] = Robot{static_cast<std::uint16_t>(i), {T(19) + T(0.7) * static_cast<T>(i), T(1)}, T(1.5), T(12), T(8)};
        start_one(i, robots[i], mode);
      }
      for (std::uint16_t round = 1; round <= 12; ++round) {
        for (std::size_t i = 0; i < kTeam; ++i) {
          REQUIRE(g_team[i].begin_period(round, robots[i], kWide, kPeriod) == eta::Status::Ok);
          for (std::size_t k = 0; k < kTargets; ++k) {
            if ((k + round) % 7 == 0) continue;  // targets come and go
            const T x = T(1) + T(0.8) * static_cast<T>(k) + T(0.3) * static_cast<T>(round);
            const Pt at{x > 39 ? x - 38 : x, T(0.5) + T(1.7) * static_cast<T>(k % 20)};
            if (dist2(at, robots[i].pos) <= robots[i].sensing * robots[i].sensing) {
              (void)g_team[i].observe_target(Target{static_cast<std::uint8_t>(k), at, static_cast<std::uint8_t>(1 + k % 2)});
            }
          }
          for (const Rc& o : obstacles) (void)g_team[i].observe_obstacle(o);
          for (int e = 0; e < 6; ++e) {
            const T x = T(0.5) + T(1.9) * static_cast<T>((round * 6 + e) % 20);
            (void)g_team[i].observe_explored(Rc{{x, T(30)}, {x + T(1.5), T(31.5)}});  // beyond the own squares
          }
          CHECK(g_team[i].share() == eta::Status::Ok);
        }
        for (std::size_t i = 0; i < kTeam; ++i) (void)g_team[i].receive();
        for (std::size_t i = 0; i < kTeam; ++i) CHECK(g_team[i].plan() == eta::Status::Ok);
        for (std::size_t i = 0; i < kTeam; ++i) CHECK(g_team[i].exchange() == eta::Status::Ok);
        for (std::size_t i = 0; i < kTeam; ++i) (void)g_team[i].receive();
        for (std::size_t i = 0; i < kTeam; ++i) CHECK(g_team[i].update() == eta::Status::Ok);
        for (std::size_t i = 0; i < kTeam; ++i) {
          const Pt p = g_team[i].next_position();
          // Reachable among what the robot knows, and it knows every obstacle within its reach
          // (the store keeps the nearest): so the move is truly free.
          CHECK(eta::model::reachable(robots[i].pos, p, robots[i].speed * kPeriod, kWide, g_team[i].obstacles(), g_reach));
          for (const Rc& o : obstacles) {
            const T dx = o.lo.x > robots[i].pos.x ? o.lo.x - robots[i].pos.x : (robots[i].pos.x > o.hi.x ? robots[i].pos.x - o.hi.x : 0);
            const T dy = o.lo.y > robots[i].pos.y ? o.lo.y - robots[i].pos.y : (robots[i].pos.y > o.hi.y ? robots[i].pos.y - o.hi.y : 0);
            if (dx + dy > robots[i].speed * kPeriod) continue;
            bool known = false;
            for (const Rc& k : g_team[i].obstacles()) {
              known = known || (k.lo.x <= o.lo.x && k.lo.y <= o.lo.y && k.hi.x >= o.hi.x && k.hi.y >= o.hi.y);
            }
            CHECK(known);
          }
          robots[i].pos = p;
          g_net.place(i, robots[i].id, eta::model::Point<float>{static_cast<float>(p.x), static_cast<float>(p.y)},
                      static_cast<float>(robots[i].comm));
        }
      }
      std::uint32_t overflow = 0;
      for (std::size_t i = 0; i < kTeam; ++i) {
        const auto& o = g_team[i].telemetry().overflow;
        overflow += o.total();
        CHECK(g_team[i].targets().size() <= eta::kMaxTargets);
        CHECK(g_team[i].obstacles().size() == eta::kMaxObstacles);
        CHECK(o.obstacles_replaced + o.obstacles_dropped > 0);
        CHECK(o.explored_dropped > 0);
      }
      CHECK(overflow > 0);
    }
  }
}
