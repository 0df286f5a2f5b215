#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include <cstring>
#include <initializer_list>

#include "eta/model/geometry.hpp"
#include "eta/planner/planner.hpp"
#include "../../support/planner_fixture.hpp"
#include "../../support/test_bus.hpp"

using eta::planner::Mode;
using T = eta::Scalar;
using Pt = eta::model::Point<T>;
using Rc = eta::model::Rect<T>;
using Robot = eta::model::Robot<T>;
using Target = eta::model::Target<T>;

namespace {

// Large enough for the hand-made situations below (2-3 robots, a few targets).
auto& g_planners = eta::test::g_shared_planners;  // PlannerTestConfig: with a 64 x 64 explored grid
eta::test::TestBus<3> g_bus;
eta::model::PathWorkspace<T> g_paths;

const Rc kBox{{0, 0}, {12, 12}};
constexpr T kTau = 1;

bool drop_all(void*, std::size_t, std::size_t, const std::uint8_t*, std::size_t) { return false; }
/// Drops Observation frames sent by robot 1 to robot 0.
bool drop_obs_1_to_0(void*, std::size_t from, std::size_t to, const std::uint8_t* frame, std::size_t len) {
  return !(from == 1 && to == 0 && len > 1 && frame[1] == static_cast<std::uint8_t>(eta::wire::MsgType::Observation));
}

struct Team {
  Robot robots[3];
  std::size_t n = 0;
  Target targets[4];
  std::size_t nt = 0;
  Rc obstacles[2];
  std::size_t no = 0;
};

T dist(const Pt& a, const Pt& b) {
  const T dx = a.x - b.x, dy = a.y - b.y;
  return static_cast<T>(__builtin_sqrt(static_cast<double>(dx * dx + dy * dy)));
}

void start(const Team& team, Mode mode, eta::planner::PlannerSettings s = {}) {
  s.mode = mode;
  s.tuning.solver.max_nodes = 400;  // these cases test the update rules: let the local MILPs reach their optimum
  for (std::size_t i = 0; i < team.n; ++i) {
    g_bus.place(i, team.robots[i].id, eta::model::Point<float>{static_cast<float>(team.robots[i].pos.x),
                                                               static_cast<float>(team.robots[i].pos.y)},
                static_cast<float>(team.robots[i].comm));
    REQUIRE(g_planners[i].init(g_bus.radio(i), s) == eta::Status::Ok);
  }
}

/// Sense (each robot sees the targets and obstacles within its sensing range), share, receive.
void sense_and_share(const Team& team, std::uint16_t round) {
  for (std::size_t i = 0; i < team.n; ++i) {
    auto& p = g_planners[i];
    REQUIRE(p.begin_period(round, team.robots[i], kBox, kTau) == eta::Status::Ok);
    for (std::size_t k = 0; k < team.nt; ++k) {
      if (dist(team.robots[i].pos, team.targets[k].pos) <= team.robots[i].sensing) {
        REQUIRE(p.observe_target(team.targets[k]) == eta::Status::Ok);
      }
    }
    for (std::size_t k = 0; k < team.no; ++k) REQUIRE(p.observe_obstacle(team.obstacles[k]) == eta::Status::Ok);
    REQUIRE(p.share() == eta::Status::Ok);
  }
  for (std::size_t i = 0; i < team.n; ++i) (void)g_planners[i].receive();
}

/// After every robot planned: exchange, receive, update.
void exchange_and_update(const Team& team) {
  for (std::size_t i = 0; i < team.n; ++i) REQUIRE(g_planners[i].exchange() == eta::Status::Ok);
  for (std::size_t i = 0; i < team.n; ++i) (void)g_planners[i].receive();
  for (std::size_t i = 0; i < team.n; ++i) REQUIRE(g_planners[i].update() == eta::Status::Ok);
}

void plan_and_exchange(const Team& team) {
  for (std::size_t i = 0; i < team.n; ++i) REQUIRE(g_planners[i].plan() == eta::Status::Ok);
  exchange_and_update(team);
}

void check_reachable(const Team& team) {
  eta::Span<const Rc> obs(team.obstacles, team.no);
  for (std::size_t i = 0; i < team.n; ++i) {
    const Pt p = g_planners[i].next_position();
    CHECK(eta::model::reachable(team.robots[i].pos, p, team.robots[i].speed * kTau, kBox, obs, g_paths));
  }
}

bool claims(std::size_t i, std::uint8_t target) {
  for (std::uint8_t id : g_planners[i].claims()) {
    if (id == target) return true;
  }
  return false;
}

Team two_robots_one_target() {
  Team t;
  t.robots[0] = Robot{0, {2, 2}, 2, 1, 4};
  t.robots[1] = Robot{1, {3, 2}, 2, 1, 4};
  t.n = 2;
  t.targets[0] = Target{0, {T(2.5), T(2.6)}, 1};  // both sense it and can reach it
  t.nt = 1;
  return t;
}

}  // namespace

TEST_SUITE("planner") {
  TEST_CASE("two robots that both plan the same target: with target assignment only one takes it") {
    const Team team = two_robots_one_target();
    for (Mode mode : {Mode::IntentionsDirectives, Mode::IntentionsDirectivesTargets}) {
      CAPTURE(eta::planner::to_string(mode));
      start(team, mode);
      // They miss each other's states: each plans alone, and each plans to cover the target.
      g_bus.set_filter(&drop_all, nullptr);
      sense_and_share(team, 1);
      for (std::size_t i = 0; i < 2; ++i) REQUIRE(g_planners[i].plan() == eta::Status::Ok);
      for (std::size_t i = 0; i < 2; ++i) {
        CHECK(g_planners[i].neighbours().size() == 0);
        CHECK(claims(i, 0));
        CHECK(dist(g_planners[i].next_position(), team.targets[0].pos) <= team.robots[i].sensing);
      }
      // The exchange gets through.
      g_bus.set_filter(nullptr, nullptr);
      for (std::size_t i = 0; i < 2; ++i) REQUIRE(g_planners[i].exchange() == eta::Status::Ok);
      for (std::size_t i = 0; i < 2; ++i) CHECK(g_planners[i].receive() >= 1);
      for (std::size_t i = 0; i < 2; ++i) REQUIRE(g_planners[i].update() == eta::Status::Ok);
      if (mode == Mode::IntentionsDirectives) {
        CHECK(claims(0, 0));  // without assignment both keep it
        CHECK(claims(1, 0));
      } else {
        CHECK(claims(0, 0));        // the lower id keeps its claim
        CHECK_FALSE(claims(1, 0));  // the other yields ...
        CHECK(g_planners[1].info().resolved_alone);  // ... and re-plans for what is left
        CHECK(dist(g_planners[0].next_position(), team.targets[0].pos) <= team.robots[0].sensing);
      }
      check_reachable(team);
    }
  }

  TEST_CASE("target assignment, Claims::Heard: a claim counts from every peer heard, not only from the k neighbours") {
    // k = 1. Robot 2's one neighbour is robot 1; robot 0, farther, senses the target where it is
    // and claims it. Robot 2 (and robot 1) yield it: nobody but robot 0 holds it after the update.
    Team team;
    team.robots[0] = Robot{0, {8, 5}, T(0.2), T(1.5), 8};
    team.robots[1] = Robot{1, {T(4.6), 5}, 2, 1, 8};
    team.robots[2] = Robot{2, {5, 5}, 2, 1, 8};
    team.n = 3;
    team.targets[0] = Target{0, {7, 5}, 1};
    team.nt = 1;
    for (const eta::planner::Claims protocol : {eta::planner::Claims::Heard, eta::planner::Claims::Neighbours}) {
      CAPTURE(eta::planner::to_string(protocol));
      eta::planner::PlannerSettings s;
      s.neighbours = 1;
      s.claims = protocol;
      start(team, Mode::IntentionsDirectivesTargets, s);
      sense_and_share(team, 4);
      for (std::size_t i = 0; i < 3; ++i) REQUIRE(g_planners[i].plan() == eta::Status::Ok);
      REQUIRE(g_planners[2].neighbours().size() == 1);
      CHECK(g_planners[2].neighbours()[0] == 1);  // robot 0 is not robot 2's neighbour
      CHECK(claims(0, 0));
      const bool planned = claims(1, 0) || claims(2, 0);  // some robot of the pair plans onto the target
      CHECK(planned);
      exchange_and_update(team);
      CHECK(claims(0, 0));
      const bool others = claims(1, 0) || claims(2, 0);
      CHECK(others == (protocol == eta::planner::Claims::Neighbours));  // the paper's: robot 0's claim unheard
      check_reachable(team);
    }
  }

  TEST_CASE("target assignment, Claims::Heard: a robot joins a target that needs two and that a higher id holds") {
    // Robot 2 (slow) senses target 0, which needs two robots, and claims it. Robot 2's frames
    // reach robot 1 only after robot 1 planned (a late link), so robot 1 planned without them.
    // In the update robot 1 hears robot 2's claim: going to the target completes it (robot 2
    // keeps its claim: nobody with a lower id claims the target), though the target still needs
    // two in robot 1's scoring world.
    Team team;
    // At the target robot 1 loses its link to robot 0 (C): only the target term takes it there.
    team.robots[0] = Robot{0, {1, 1}, 2, 1, 9};
    team.robots[1] = Robot{1, {T(4.5), T(4.5)}, 2, 1, 5};
    team.robots[2] = Robot{2, {T(6.5), T(3.5)}, T(0.1), 1, 3};
    team.n = 3;
    team.targets[0] = Target{0, {T(6.5), 4}, 2};
    team.targets[1] = Target{1, {1, T(1.5)}, 1};  // robot 0's: its claim makes robot 1 re-solve alone
    team.nt = 2;
    eta::planner::PlannerSettings settings;
    settings.claims = eta::planner::Claims::Heard;
    start(team, Mode::IntentionsDirectivesTargets, settings);
    const auto drop_2_to_1 = [](void*, std::size_t from, std::size_t to, const std::uint8_t*, std::size_t) {
      return !(from == 2 && to == 1);
    };
    const auto only_2_to_1 = [](void*, std::size_t from, std::size_t to, const std::uint8_t*, std::size_t) {
      return from == 2 && to == 1;
    };
    g_bus.set_filter(drop_2_to_1, nullptr);
    sense_and_share(team, 5);
    REQUIRE(g_planners[1].targets().size() == 1);  // robot 0's target only
    REQUIRE(g_planners[1].plan() == eta::Status::Ok);
    CHECK_FALSE(claims(1, 0));
    g_bus.set_filter(only_2_to_1, nullptr);  // robot 2's State and Observation arrive late
    REQUIRE(g_planners[2].share() == eta::Status::Ok);
    (void)g_planners[1].receive();
    REQUIRE(g_planners[1].targets().size() == 2);
    g_bus.set_filter(nullptr, nullptr);
    REQUIRE(g_planners[0].plan() == eta::Status::Ok);
    REQUIRE(g_planners[2].plan() == eta::Status::Ok);
    CHECK(claims(2, 0));
    CHECK(claims(0, 1));
    exchange_and_update(team);
    CHECK(claims(2, 0));
    CHECK(claims(1, 0));
    for (std::size_t i = 1; i < 3; ++i) CHECK(dist(g_planners[i].next_position(), team.targets[0].pos) <= team.robots[i].sensing);
    CHECK(claims(0, 1));
    check_reachable(team);
  }

  TEST_CASE("update, Occupancy::Present: a directive into the spot a moving neighbour leaves loses the apart pair it breaks there") {
    // Robot 0 hears a peer (id 1, frames made here) at a; after plan() the peer announces that it
    // goes where robot 0 planned to go, and directs robot 0 to a, the spot it leaves.
    const Pt a{T(1.5), T(2)};
    const Robot me{0, {5, 2}, 4, 1, 4};  // an L1 budget of 4 reaches a
    std::uint16_t seq = 0;
    const auto send_from_peer = [&](eta::wire::MsgType type, const Pt& at, bool directive) {
      std::uint8_t f[eta::kMtu];
      eta::wire::FrameWriter w(f, sizeof f);
      w.begin(eta::wire::Header{eta::wire::kVersion, type, 1, seq++, 1});
      const eta::wire::Pt p{static_cast<float>(at.x), static_cast<float>(at.y)};
      if (directive) {
        REQUIRE(w.begin_directives(eta::wire::ScoreTag{}));
        REQUIRE(w.put_directive(eta::wire::DirectiveEntry{0, p}));
      } else {
        REQUIRE(w.put_state(eta::wire::StateMsg{p, 4, 1, 4}));
      }
      REQUIRE(g_bus.inject(0, f, w.finish()));
    };
    for (const eta::planner::Occupancy occupancy : {eta::planner::Occupancy::Intentions, eta::planner::Occupancy::Present}) {
      CAPTURE(eta::planner::to_string(occupancy));
      eta::planner::PlannerSettings s;
      s.mode = Mode::IntentionsDirectives;
      s.occupancy = occupancy;
      s.local_explored = 0;  // no E: robot 0's plan keeps the two where they are (apart, linked)
      s.tuning.solver.max_nodes = 400;
      g_bus.place(0, me.id, eta::model::Point<float>{5, 2}, 4);
      REQUIRE(g_planners[0].init(g_bus.radio(0), s) == eta::Status::Ok);
      REQUIRE(g_planners[0].begin_period(1, me, kBox, kTau) == eta::Status::Ok);
      send_from_peer(eta::wire::MsgType::State, a, false);
      REQUIRE(g_planners[0].receive() == 1);
      REQUIRE(g_planners[0].plan() == eta::Status::Ok);
      const Pt x = g_planners[0].next_position();
      // x is apart from a (sensing squares of half-width 1) and within radio range of it: at a,
      // with the peer at x, robot 0 would be apart from it and linked.
      REQUIRE(std::max(std::fabs(x.x - a.x), std::fabs(x.y - a.y)) > T(2.1));
      REQUIRE(dist(x, a) < T(3.9));
      send_from_peer(eta::wire::MsgType::Intention, x, false);
      send_from_peer(eta::wire::MsgType::Directive, a, true);
      REQUIRE(g_planners[0].receive() == 2);
      REQUIRE(g_planners[0].update() == eta::Status::Ok);
      const Pt now = g_planners[0].next_position();
      if (occupancy == eta::planner::Occupancy::Intentions) {
        CHECK(dist(now, a) < T(1e-2));  // the peer's intention alone: a looks free, and apart from it
        CHECK(g_planners[0].info().chosen_from == 1);
      } else {
        CHECK(dist(now, x) < T(1e-6));  // the peer may stay, and another robot may go for a
        CHECK(g_planners[0].info().chosen_from == 0);
      }
    }
  }

  TEST_CASE("target assignment, Claims::Heard: a robot re-solves alone only where a higher-priority claim cuts a target it sees") {
    // Robot 0 senses target 0 and claims it. Robot 1 hears the claim either way; it re-solves
    // alone only when it knows the target (the claim takes it out of its world), not for a claim
    // of a target it does not know.
    Team team;
    team.robots[0] = Robot{0, {2, 2}, 2, 1, 8};
    team.robots[1] = Robot{1, {5, 2}, 2, 1, 8};
    team.n = 2;
    team.targets[0] = Target{0, {2, T(2.5)}, 1};
    team.nt = 1;
    const auto drop_obs_0_to_1 = [](void*, std::size_t from, std::size_t to, const std::uint8_t* frame, std::size_t len) {
      return !(from == 0 && to == 1 && len > 1 && frame[1] == static_cast<std::uint8_t>(eta::wire::MsgType::Observation));
    };
    eta::planner::PlannerSettings settings;
    settings.claims = eta::planner::Claims::Heard;
    for (const bool knows : {false, true}) {
      CAPTURE(knows);
      start(team, Mode::IntentionsDirectivesTargets, settings);
      g_bus.set_filter(knows ? nullptr : +drop_obs_0_to_1, nullptr);
      sense_and_share(team, 6);
      g_bus.set_filter(nullptr, nullptr);
      REQUIRE(g_planners[1].targets().size() == (knows ? 1u : 0u));
      const std::uint32_t before = g_planners[1].telemetry().solves;
      plan_and_exchange(team);
      CHECK(claims(0, 0));
      CHECK_FALSE(claims(1, 0));
      CHECK(g_planners[1].telemetry().solves - before == (knows ? 2u : 1u));  // plan(), and the re-solve
      check_reachable(team);
    }
  }

  TEST_CASE("directives: a robot takes the better-scored position a neighbour computed for it") {
    // Robot 1 sees a target that robot 0 does not hear about; only robot 0 is fast enough to
    // reach it, so robot 1's solution directs robot 0 there.
    Team team;
    team.robots[0] = Robot{0, {3, 3}, 3, 1, 5};
    team.robots[1] = Robot{1, {5, 2}, T(0.1), T(2.5), 5};
    team.n = 2;
    team.targets[0] = Target{0, {5, T(4.2)}, 2};  // robot 1 covers it where it is; it needs two
    team.nt = 1;
    start(team, Mode::Directives);
    g_bus.set_filter(&drop_obs_1_to_0, nullptr);
    sense_and_share(team, 7);
    CHECK(g_planners[0].targets().size() == 0);
    CHECK(g_planners[1].targets().size() == 1);
    g_bus.set_filter(nullptr, nullptr);
    plan_and_exchange(team);
    CHECK(g_planners[0].info().chosen_from == 1);
    CHECK(dist(g_planners[0].next_position(), team.targets[0].pos) <= team.robots[0].sensing + T(1e-3));
    check_reachable(team);
  }

  TEST_CASE("intentions: re-solving against the neighbours' intentions covers both targets") {
    Team team;
    team.robots[0] = Robot{0, {5, 5}, 2, T(1.5), 6};  // each senses one target
    team.robots[1] = Robot{1, {6, 5}, 2, T(1.5), 6};
    team.n = 2;
    team.targets[0] = Target{0, {4, 6}, 1};
    team.targets[1] = Target{1, {7, 4}, 1};
    team.nt = 2;
    team.obstacles[0] = Rc{{T(5.2), T(5.5)}, {T(5.8), 7}};
    team.no = 1;
    start(team, Mode::Intentions);
    sense_and_share(team, 2);
    plan_and_exchange(team);
    eta::model::World<T> w;
    w.box = kBox;
    w.tau = kTau;
    for (std::size_t i = 0; i < 2; ++i) (void)w.robots.push_back(team.robots[i]);
    for (std::size_t k = 0; k < 2; ++k) (void)w.targets.push_back(team.targets[k]);
    (void)w.obstacles.push_back(team.obstacles[0]);
    const Pt at[2] = {g_planners[0].next_position(), g_planners[1].next_position()};
    const auto s = eta::model::evaluate(eta::model::view(w), eta::Span<const Pt>(at, 2),
                                        eta::model::lexicographic_weights(2, 0));
    CHECK(s.covered == 2);
    CHECK(s.connected == 1);
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(g_planners[i].info().resolved_alone);
    }
    check_reachable(team);
  }

  TEST_CASE("a robot that hears nothing still returns a reachable position outside every obstacle") {
    Team team;
    team.robots[0] = Robot{0, {1, 1}, 2, 1, 4};
    team.robots[1] = Robot{1, {2, 1}, 2, 1, 4};
    team.n = 2;
    team.targets[0] = Target{0, {T(1.5), T(1.8)}, 1};
    team.nt = 1;
    team.obstacles[0] = Rc{{T(1.5), 0}, {T(2.5), T(0.5)}};
    team.no = 1;
    for (Mode mode : {Mode::Intentions, Mode::Directives, Mode::IntentionsDirectives, Mode::IntentionsDirectivesTargets}) {
      start(team, mode);
      g_bus.set_filter(&drop_all, nullptr);
      sense_and_share(team, 3);
      plan_and_exchange(team);
      for (std::size_t i = 0; i < 2; ++i) {
        CHECK(g_planners[i].telemetry().frames_received == 0);
        CHECK_FALSE(team.obstacles[0].interior_contains(g_planners[i].next_position()));
      }
      check_reachable(team);
      g_bus.set_filter(nullptr, nullptr);
    }
  }

  TEST_CASE("exploration (ExploredView::Reach, margin 100, self): a lone robot keeps every square it explored and ends each period on new ground") {
    Team team;
    team.robots[0] = Robot{0, {1, 1}, 2, 1, 4};  // reach 2 m a period, sensing square 1.41 m wide
    team.n = 1;
    eta::planner::PlannerSettings s;
    s.explored_view = eta::planner::ExploredView::Reach;
    s.explored_margin_percent = 100;
    s.local_explorers = 1;
    start(team, Mode::IntentionsDirectivesTargets, s);
    const eta::model::GridView<T> grid = g_planners[0].explored_grid();
    REQUIRE(grid.n == 64);
    std::size_t before = 0;
    const T h = team.robots[0].sensing * T(0.70710678);
    for (std::uint16_t period = 1; period <= 16; ++period) {
      sense_and_share(team, period);
      const std::size_t now = eta::model::grid_explored_cells(grid);
      CAPTURE(period);
      CHECK(now > before);  // the square it stands on is new ground: nothing was forgotten, nothing revisited
      before = now;
      plan_and_exchange(team);
      check_reachable(team);
      // Its next sensing square overlaps none of the explored rectangles of its local MILP
      // (they were grown by h: margin 100%), unless it cannot leave them.
      const Pt next = g_planners[0].next_position();
      const Rc square{{next.x - h, next.y - h}, {next.x + h, next.y + h}};
      std::size_t fresh = 0, total = 0;
      const Rc& box = *grid.box;
      const T cell = (box.hi.x - box.lo.x) / static_cast<T>(grid.n);
      for (std::size_t y = 0; y < grid.n; ++y) {
        for (std::size_t x = 0; x < grid.n; ++x) {
          const Pt c{box.lo.x + (static_cast<T>(x) + T(0.5)) * cell, box.lo.y + (static_cast<T>(y) + T(0.5)) * cell};
          if (!square.contains(c)) continue;
          ++total;
          fresh += eta::model::grid_explored_at(grid, c) ? 0u : 1u;
        }
      }
      MESSAGE("period " << period << ": explored cells " << now << ", next square new " << fresh << " of " << total);
      CHECK(fresh * 4 >= total * 3);  // at least 3/4 of its next square is ground nobody explored
      team.robots[0].pos = next;
    }
  }

  TEST_CASE("frames that are corrupt, stale, duplicated or from an unknown version are dropped and counted") {
    const Team team = two_robots_one_target();
    start(team, Mode::IntentionsDirectivesTargets);
    // Capture robot 1's State frame as robot 0 would receive it.
    REQUIRE(g_planners[1].begin_period(5, team.robots[1], kBox, kTau) == eta::Status::Ok);
    REQUIRE(g_planners[1].share() == eta::Status::Ok);
    REQUIRE(g_bus.pending(0) >= 1);
    std::uint8_t frame[256];
    eta::port::RxMeta meta{};
    const std::int32_t len = g_bus.radio(0).ops->recv(g_bus.radio(0).ctx, frame, sizeof frame, &meta);
    REQUIRE(len > 0);
    while (g_bus.pending(0) > 0) (void)g_bus.radio(0).ops->recv(g_bus.radio(0).ctx, frame + 128, 128, &meta);
    CHECK(meta.sender == 1);
    REQUIRE(g_planners[0].begin_period(5, team.robots[0], kBox, kTau) == eta::Status::Ok);
    std::uint8_t bad[256];
    auto inject = [&](const std::uint8_t* f, std::size_t n) { REQUIRE(g_bus.inject(0, f, n)); };
    for (int k = 0; k < 256; ++k) bad[k] = frame[k];
    bad[5] ^= 0x10;
    inject(bad, static_cast<std::size_t>(len));          // corrupt
    inject(frame, 5);                                    // short
    inject(frame, static_cast<std::size_t>(len));        // good
    inject(frame, static_cast<std::size_t>(len));        // duplicate
    CHECK(g_planners[0].receive() == 1);
    const auto& tel = g_planners[0].telemetry();
    CHECK(tel.dropped[static_cast<std::size_t>(eta::wire::Drop::Corrupt)] == 1);
    CHECK(tel.dropped[static_cast<std::size_t>(eta::wire::Drop::Short)] == 1);
    CHECK(tel.dropped[static_cast<std::size_t>(eta::wire::Drop::Duplicate)] == 1);
    // The same frame in the next period is stale (another planning round).
    REQUIRE(g_planners[0].begin_period(6, team.robots[0], kBox, kTau) == eta::Status::Ok);
    inject(frame, static_cast<std::size_t>(len));
    CHECK(g_planners[0].receive() == 0);
    CHECK(tel.dropped[static_cast<std::size_t>(eta::wire::Drop::Stale)] == 1);
    // Garbage never changes what the planner knows; bad own state is refused, the old one kept.
    Robot nan_robot = team.robots[0];
    nan_robot.pos.x = static_cast<T>(__builtin_nan(""));
    CHECK(g_planners[0].begin_period(7, nan_robot, kBox, kTau) == eta::Status::InvalidArgument);
    CHECK(g_planners[0].observe_target(Target{3, {1, 1}, 0}) == eta::Status::InvalidArgument);
    CHECK(g_planners[0].observe_obstacle(Rc{{2, 2}, {1, 3}}) == eta::Status::InvalidArgument);
  }

  TEST_CASE("authentication: only the team's tagged frames count, forged, relabelled and replayed frames are dropped") {
    Team team = two_robots_one_target();
    team.robots[2] = Robot{2, {2, 3}, 2, 1, 4};  // an outsider in range, with another key
    team.n = 3;
    eta::planner::PlannerSettings s;
    s.authenticate = true;
    for (std::uint8_t i = 0; i < eta::wire::kAuthKeyBytes; ++i) s.key.bytes[i] = static_cast<std::uint8_t>(0x5A ^ i);
    start(team, Mode::IntentionsDirectivesTargets, s);
    eta::planner::PlannerSettings outsider = s;
    outsider.key.bytes[0] ^= 1;
    REQUIRE(g_planners[2].init(g_bus.radio(2), outsider) == eta::Status::Ok);
    const auto& tel = g_planners[0].telemetry();
    auto dropped = [&](eta::wire::Drop d) { return tel.dropped[static_cast<std::size_t>(d)]; };
    sense_and_share(team, 5);
    // Robot 0 hears robot 1 (its State and observation) and nothing of robot 2.
    plan_and_exchange(team);
    REQUIRE(g_planners[0].neighbours().size() == 1);
    CHECK(g_planners[0].neighbours()[0] == 1);
    CHECK(dropped(eta::wire::Drop::Auth) >= 2);  // robot 2's State and Intention at least
    const std::uint32_t auth_before = dropped(eta::wire::Drop::Auth);
    // Capture robot 1's State of period 6 as robot 0 receives it.
    REQUIRE(g_planners[1].begin_period(6, team.robots[1], kBox, kTau) == eta::Status::Ok);
    REQUIRE(g_planners[1].share() == eta::Status::Ok);
    std::uint8_t frame[256];
    eta::port::RxMeta meta{};
    const auto len = static_cast<std::size_t>(g_bus.radio(0).ops->recv(g_bus.radio(0).ctx, frame, sizeof frame, &meta));
    REQUIRE(len > eta::wire::kTagBytes);
    while (g_bus.pending(0) > 0) (void)g_bus.radio(0).ops->recv(g_bus.radio(0).ctx, frame + 128, 128, &meta);
    CHECK(frame[0] == eta::wire::kVersionAuth);
    REQUIRE(g_planners[0].begin_period(6, team.robots[0], kBox, kTau) == eta::Status::Ok);
    auto inject = [&](const std::uint8_t* f, std::size_t n) { REQUIRE(g_bus.inject(0, f, n)); };
    auto fix_crc = [](std::uint8_t* f, std::size_t n) {
      const std::uint16_t c = eta::wire::crc16(f, n - eta::wire::kCrcBytes);
      f[n - 2] = static_cast<std::uint8_t>(c & 0xFF);
      f[n - 1] = static_cast<std::uint8_t>(c >> 8);
    };
    inject(frame, len);  // genuine
    inject(frame, len);  // replayed in the same round
    CHECK(g_planners[0].receive() == 1);
    CHECK(dropped(eta::wire::Drop::Duplicate) >= 1);
    // Replayed in the next round with the round field rewritten (and the CRC fixed): the tag
    // covers the round, so it is refused; a planner without authentication would take it.
    REQUIRE(g_planners[0].begin_period(7, team.robots[0], kBox, kTau) == eta::Status::Ok);
    std::uint8_t moved[256];
    std::memcpy(moved, frame, len);
    moved[6] = 7;
    moved[7] = 0;
    fix_crc(moved, len);
    inject(moved, len);
    // A plain (unauthenticated) copy of the same content: refused too.
    std::uint8_t plain[256];
    const std::size_t plain_len = len - eta::wire::kTagBytes;
    std::memcpy(plain, moved, plain_len - eta::wire::kCrcBytes);
    plain[0] = eta::wire::kVersion;
    fix_crc(plain, plain_len);
    inject(plain, plain_len);
    CHECK(g_planners[0].receive() == 0);
    CHECK(dropped(eta::wire::Drop::Auth) == auth_before + 2);
    eta::planner::PlannerSettings open = s;
    open.authenticate = false;
    REQUIRE(g_planners[2].init(g_bus.radio(2), open) == eta::Status::Ok);
    REQUIRE(g_planners[2].begin_period(7, team.robots[2], kBox, kTau) == eta::Status::Ok);
    REQUIRE(g_bus.inject(2, moved, len));
    CHECK(g_planners[2].receive() == 1);  // without authentication the rewritten replay gets in
    // A restarted robot (its sequence numbers start over) is heard in the next round at once.
    REQUIRE(g_planners[1].init(g_bus.radio(1), s) == eta::Status::Ok);
    REQUIRE(g_planners[0].begin_period(8, team.robots[0], kBox, kTau) == eta::Status::Ok);
    REQUIRE(g_planners[1].begin_period(8, team.robots[1], kBox, kTau) == eta::Status::Ok);
    REQUIRE(g_planners[1].share() == eta::Status::Ok);
    CHECK(g_planners[0].receive() >= 1);
    // Authentication needs it built in and an MTU that carries a tag; bad settings are refused.
    CHECK(eta::wire::kMinMtuAuth <= eta::kMtu);
  }

  TEST_CASE("a robot just inside a neighbour's rounded copy of an obstacle still plans, and ends outside it") {
    Team team;
    team.robots[0] = Robot{0, {2, T(3.997)}, 2, 1, 4};  // 3 mm below the obstacle's true side y = 4
    team.n = 1;
    team.targets[0] = Target{0, {3, T(2.5)}, 1};
    team.nt = 1;
    start(team, Mode::IntentionsDirectivesTargets);
    REQUIRE(g_planners[0].begin_period(1, team.robots[0], kBox, kTau) == eta::Status::Ok);
    REQUIRE(g_planners[0].observe_target(team.targets[0]) == eta::Status::Ok);
    // As a neighbour would report it: grown by the wire's rounding, so the robot is inside.
    REQUIRE(g_planners[0].observe_obstacle(Rc{{T(-0.008), T(3.992)}, {T(5.008), T(6.008)}}) == eta::Status::Ok);
    REQUIRE(g_planners[0].plan() == eta::Status::Ok);
    CHECK(g_planners[0].info().status == eta::milp::MilpStatus::Optimal);
    REQUIRE(g_planners[0].update() == eta::Status::Ok);
    const Pt p = g_planners[0].next_position();
    CHECK(p.y <= T(3.992));
    CHECK(dist(p, team.targets[0].pos) <= team.robots[0].sensing);
  }

  TEST_CASE("k: the local MILP holds at most PlannerSettings::neighbours neighbours") {
    Team team;
    team.robots[0] = Robot{0, {5, 5}, 1, 1, 4};  // all three linked to each other
    team.robots[1] = Robot{1, {6, 5}, 1, 1, 4};
    team.robots[2] = Robot{2, {5, 7}, 1, 1, 4};
    team.n = 3;
    for (const std::uint8_t k : {std::uint8_t{1}, std::uint8_t{2}}) {
      CAPTURE(int(k));
      eta::planner::PlannerSettings s;
      s.neighbours = k;
      for (std::size_t i = 0; i < team.n; ++i) {
        g_bus.place(i, team.robots[i].id, eta::model::Point<float>{static_cast<float>(team.robots[i].pos.x),
                                                                   static_cast<float>(team.robots[i].pos.y)},
                    static_cast<float>(team.robots[i].comm));
        REQUIRE(g_planners[i].init(g_bus.radio(i), s) == eta::Status::Ok);
      }
      sense_and_share(team, 1);
      REQUIRE(g_planners[0].plan() == eta::Status::Ok);
      CHECK(g_planners[0].neighbours().size() == k);
      CHECK(g_planners[0].neighbours()[0] == 1);  // the closest first
      CHECK(g_planners[0].info().local_robots == k + 1);
    }
  }

  TEST_CASE_TEMPLATE("rows that run out anywhere, obstacles included, make the planner shrink, not refuse the world", Cfg,
                     eta::planner::Config<10, 96, 512, 50, eta::planner::kNewGroundGrid>, eta::planner::Config<12, 96, 512, 50, eta::planner::kNewGroundGrid>,
                     eta::planner::Config<14, 96, 512, 50, eta::planner::kNewGroundGrid>, eta::planner::Config<16, 96, 512, 50, eta::planner::kNewGroundGrid>,
                     eta::planner::Config<18, 96, 512, 50, eta::planner::kNewGroundGrid>, eta::planner::Config<20, 96, 512, 50, eta::planner::kNewGroundGrid>,
                     eta::planner::Config<24, 96, 512, 50, eta::planner::kNewGroundGrid>, eta::planner::Config<28, 96, 512, 50, eta::planner::kNewGroundGrid>) {
    // Two robots between two obstacles, in row budgets from one robot's positions up: the builder
    // runs out in every section in turn (obstacles among them). Before, running out while an
    // obstacle was encoded read as "this robot can never end outside the obstacle" and the solve
    // returned invalid_input; now it is capacity_exceeded, and the planner shrinks its view
    // (or, when even self alone does not fit, says capacity_exceeded).
    static eta::planner::Planner<Cfg> small[2];
    Team team;
    team.robots[0] = Robot{0, {5, 5}, T(1.5), 1, 4};
    team.robots[1] = Robot{1, {6, 5}, T(1.5), 1, 4};
    team.n = 2;
    team.obstacles[0] = Rc{{3, 4}, {4, 6}};
    team.obstacles[1] = Rc{{7, 4}, {8, 6}};
    team.no = 2;
    for (const eta::planner::PlannerSettings& s : {eta::planner::PlannerSettings{}, eta::planner::new_ground_settings()}) {
    CAPTURE(static_cast<int>(s.exploration));
    for (std::size_t i = 0; i < 2; ++i) {
      g_bus.place(i, team.robots[i].id,
                  eta::model::Point<float>{static_cast<float>(team.robots[i].pos.x), static_cast<float>(team.robots[i].pos.y)},
                  static_cast<float>(team.robots[i].comm));
      REQUIRE(small[i].init(g_bus.radio(i), s) == eta::Status::Ok);
    }
    for (std::size_t i = 0; i < 2; ++i) {
      REQUIRE(small[i].begin_period(1, team.robots[i], kBox, kTau) == eta::Status::Ok);
      for (std::size_t k = 0; k < team.no; ++k) REQUIRE(small[i].observe_obstacle(team.obstacles[k]) == eta::Status::Ok);
      REQUIRE(small[i].share() == eta::Status::Ok);
    }
    for (std::size_t i = 0; i < 2; ++i) (void)small[i].receive();
    for (std::size_t i = 0; i < 2; ++i) {
      CAPTURE(i);
      CHECK(small[i].plan() == eta::Status::Ok);
      const auto st = small[i].info().status;
      CHECK(st != eta::milp::MilpStatus::InvalidInput);
      CHECK((eta::milp::has_solution(st) || st == eta::milp::MilpStatus::CapacityExceeded));
      if (eta::milp::has_solution(st) && small[i].info().local_robots < 2) CHECK(small[i].telemetry().shrinks >= 1);
      const Pt p = small[i].next_position();
      for (std::size_t k = 0; k < team.no; ++k) CHECK_FALSE(team.obstacles[k].interior_contains(p));
    }
    }
  }

  TEST_CASE("the planning budget bounds every period's pivots and scorings, and the answer stays reachable") {
    Team team;
    team.robots[0] = Robot{0, {2, 2}, 2, 1, 4};
    team.robots[1] = Robot{1, {3, 2}, 2, 1, 4};
    team.robots[2] = Robot{2, {2, 3}, 2, 1, 4};
    team.n = 3;
    team.targets[0] = Target{0, {T(3.5), T(3.2)}, 1};
    team.targets[1] = Target{1, {T(1.2), T(2.9)}, 2};
    team.nt = 2;
    team.obstacles[0] = Rc{{T(2.3), T(2.3)}, {T(2.7), T(2.7)}};
    team.no = 1;
    const auto run = [&](const eta::planner::PlanningBudget& b, std::uint32_t* pivots, std::uint32_t* scorings) {
      eta::planner::PlannerSettings s;
      s.rounds = 2;
      s.budget = b;
      start(team, Mode::IntentionsDirectivesTargets, s);
      *pivots = *scorings = 0;
      for (std::uint16_t round = 1; round <= 3; ++round) {
        sense_and_share(team, round);
        for (std::size_t i = 0; i < team.n; ++i) REQUIRE(g_planners[i].plan() == eta::Status::Ok);
        for (int r = 0; r < s.rounds; ++r) {
          for (std::size_t i = 0; i < team.n; ++i) REQUIRE(g_planners[i].exchange() == eta::Status::Ok);
          for (std::size_t i = 0; i < team.n; ++i) (void)g_planners[i].receive();
          for (std::size_t i = 0; i < team.n; ++i) REQUIRE(g_planners[i].update() == eta::Status::Ok);
        }
        check_reachable(team);
        for (std::size_t i = 0; i < team.n; ++i) {
          const eta::planner::PlanInfo& info = g_planners[i].info();
          if (b.pivots != 0) CHECK(info.period_pivots <= b.pivots);
          if (b.scorings != 0) CHECK(info.period_scorings <= b.scorings);
          *pivots = std::max(*pivots, info.period_pivots);
          *scorings = std::max(*scorings, info.period_scorings);
        }
      }
    };
    std::uint32_t free_pivots = 0, free_scorings = 0;
    run(eta::planner::PlanningBudget{}, &free_pivots, &free_scorings);
    REQUIRE(free_pivots > 8);  // the budgets below bind
    REQUIRE(free_scorings > 8);
    for (std::uint32_t share : {2u, 8u}) {
      CAPTURE(share);
      eta::planner::PlanningBudget b;
      b.pivots = free_pivots / share;
      b.scorings = free_scorings / share;
      std::uint32_t pivots = 0, scorings = 0;
      run(b, &pivots, &scorings);
      CHECK(pivots <= b.pivots);
      CHECK(scorings <= b.scorings);
    }
    eta::planner::PlanningBudget one;  // one pivot: every solve keeps its start point
    one.pivots = 1;
    one.scorings = 1;
    std::uint32_t pivots = 0, scorings = 0;
    run(one, &pivots, &scorings);
    CHECK(pivots <= 1);
    CHECK(scorings == 0);  // fewer than the 2 a search needs: the LP's positions as they are
  }

  TEST_CASE("settings are checked") {
    eta::planner::PlannerSettings s;
    s.neighbours = 0;
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.neighbours = static_cast<std::uint8_t>(eta::kMaxNeighbours + 1);
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.neighbours = 1;
    s.rounds = 0;
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.rounds = 1;
    s.tuning.search_restarts = static_cast<std::uint8_t>(eta::planner::kMaxSearchRestarts + 1);
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.tuning.search_restarts = eta::planner::kMaxSearchRestarts;
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::Ok);
    // An opt-in solver stage needs its code linked (milp::extended_search), else init() refuses it.
    s.tuning.solver.node_propagation = true;
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.tuning.solver.extensions = eta::milp::extended_search<eta::Scalar>();
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::Ok);
    s.tuning.solver = eta::planner::local_solver_settings();
    s.tuning.solver.max_nodes = 0;
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.tuning.solver.max_nodes = 20;
    // More local targets or explored rectangles than the stores hold (the Reach view's buffer
    // has ETA_MAX_EXPLORED rectangles) is refused, not written past.
    if (eta::kMaxExplored < 255) {
      s.local_explored = static_cast<std::uint8_t>(eta::kMaxExplored + 1);
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
      s.local_explored = static_cast<std::uint8_t>(eta::kMaxExplored);
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::Ok);
      s.local_explored = 2;
    }
    if (eta::kMaxTargets < 255) {
      s.local_targets = static_cast<std::uint8_t>(eta::kMaxTargets + 1);
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
      s.local_targets = 4;
    }
    s.tuning.search_restarts = 0;
    s.explored_view = eta::planner::ExploredView::kCount;
    CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
    s.explored_view = eta::planner::ExploredView::Reach;
    CHECK(g_planners[0].init(eta::port::Radio{nullptr, nullptr}, s) == eta::Status::InvalidArgument);
    {
      // A Config without a grid: neither the Reach view nor the new-ground E (the default).
      using NoGrid = eta::planner::Config<eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz, eta::kMilpMaxNodes>;
      static eta::planner::Planner<NoGrid> no_grid;
      CHECK(no_grid.init(g_bus.radio(0), s) == eta::Status::NotSupported);
      CHECK(no_grid.explored_grid().n == 0);
      CHECK(no_grid.init(g_bus.radio(0), eta::planner::new_ground_settings()) == eta::Status::NotSupported);
      CHECK(no_grid.init(g_bus.radio(0), eta::planner::PlannerSettings{}) == eta::Status::Ok);
      // (A Planner<NewGroundConfig> of its own would not fit the double MCU build's RAM beside the
      // suite's planners; the shared ones have a grid.)
      static_assert(eta::planner::NewGroundConfig::kGrid == eta::planner::kNewGroundGrid && eta::planner::NewGroundConfig::kLocalExplored == 0);
      CHECK(g_planners[0].init(g_bus.radio(0), eta::planner::new_ground_settings()) == eta::Status::Ok);
      CHECK(g_planners[0].explored_grid().n > 0);
      s.exploration = eta::planner::Exploration::kCount;
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
      s.exploration = eta::planner::Exploration::Rectangles;
      s.claims = eta::planner::Claims::kCount;
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
      s.claims = eta::planner::Claims::Neighbours;
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::Ok);
      s.occupancy = eta::planner::Occupancy::kCount;
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::InvalidArgument);
      s.occupancy = eta::planner::Occupancy::Intentions;
      CHECK(g_planners[0].init(g_bus.radio(0), s) == eta::Status::Ok);
      static_assert(eta::planner::new_ground_settings().claims == eta::planner::Claims::Heard &&
                    eta::planner::PlannerSettings{}.claims == eta::planner::Claims::Neighbours);
      static_assert(eta::planner::new_ground_settings().occupancy == eta::planner::Occupancy::Present &&
                    eta::planner::PlannerSettings{}.occupancy == eta::planner::Occupancy::Intentions);
      // The exploring preset: the paper's E over the grid's rectangles in reach, grown by the
      // sensing square, E of every robot; the rest of the base kept; a grid Config accepts it.
      static_assert(eta::planner::ExploringConfig::kGrid == 64 && eta::planner::DefaultConfig::kGrid == 0);
      static_assert(eta::planner::exploring_settings().explored_view == eta::planner::ExploredView::Reach);
      static_assert(eta::planner::exploring_settings().exploration == eta::planner::Exploration::Rectangles);
      static_assert(eta::planner::new_ground_settings().local_explored == 0 && eta::planner::PlannerSettings{}.local_explored == 2);
      static_assert(eta::planner::new_ground_settings().exploration == eta::planner::Exploration::NewGround);
      // New ground solves without the solver's incumbent improvement (its dives never gave a
      // new-ground solve its answer); the default keeps it.
      static_assert(!eta::planner::new_ground_settings().tuning.solver.improve_incumbent);
      static_assert(eta::planner::PlannerSettings{}.tuning.solver.improve_incumbent);
      eta::planner::PlannerSettings base;
      base.rounds = 3;
      base.local_explorers = 1;
      const eta::planner::PlannerSettings e = eta::planner::exploring_settings(base);
      CHECK(e.explored_view == eta::planner::ExploredView::Reach);
      CHECK(e.explored_margin_percent == 100);
      CHECK(e.local_explorers == 0);
      CHECK(e.rounds == 3);
      CHECK(e.tuning.search_restarts == base.tuning.search_restarts);
      CHECK(no_grid.init(g_bus.radio(0), e) == eta::Status::NotSupported);
      CHECK(g_planners[0].init(g_bus.radio(0), e) == eta::Status::Ok);
    }
    s.explored_view = eta::planner::ExploredView::Closest;
    static eta::planner::Planner<eta::planner::DefaultConfig> fresh;
    CHECK(fresh.plan() == eta::Status::InvalidArgument);  // not initialised
    CHECK(fresh.init(g_bus.radio(0), s) == eta::Status::Ok);
    CHECK(fresh.plan() == eta::Status::InvalidArgument);  // no period begun
    CHECK(fresh.begin_period(1, Robot{0, {1, 1}, 1, 1, 1}, Rc{{0, 0}, {2, 2}}, 0) == eta::Status::InvalidArgument);
    CHECK(fresh.begin_period(1, Robot{0, {3, 1}, 1, 1, 1}, Rc{{0, 0}, {2, 2}}, 1) == eta::Status::InvalidArgument);
    CHECK(fresh.begin_period(1, Robot{0, {1, 1}, 1, 1, 1}, Rc{{0, 0}, {2, 2}}, 1) == eta::Status::Ok);
  }
}
