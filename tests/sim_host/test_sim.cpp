#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../port/port_contract.hpp"
#include "small_scenario.hpp"
#include "eta/sim/report.hpp"
#include "eta/sim/scenario.hpp"
#include "eta/sim/simulator.hpp"
#include "eta/sim/truth.hpp"
#include "eta/wire/codec.hpp"

using namespace eta::sim;

namespace {

const char* const kSmall = eta::test::kSmallScenario;

std::string parse_error(const std::string& text) {
  Scenario s;
  return parse_scenario(text, s);
}

}  // namespace

TEST_SUITE("sim") {
  TEST_CASE("scenario files: the paper's built in, a round trip, and errors that name the line") {
    Scenario paper;
    REQUIRE(parse_scenario(paper_scenario_text(), paper) == "");
    CHECK(paper.robots.size() == 8);
    CHECK(paper.targets.size() == 6);
    CHECK(paper.obstacles.size() == 3);
    CHECK(paper.tau == 4);
    int needs_two = 0;
    for (const auto& t : paper.targets) needs_two += t.required == 2 ? 1 : 0;
    CHECK(needs_two == 1);
    Scenario again;
    REQUIRE(parse_scenario(format_scenario(paper), again) == "");
    CHECK(format_scenario(again) == format_scenario(paper));
    // Target motion: along the waypoints at its speed, then staying at the last one.
    const ScenarioTarget& t1 = paper.targets[0];
    CHECK(t1.at(0, 4).x == doctest::Approx(1.2));
    CHECK(t1.at(4, 4).x == doctest::Approx(1.2 + 0.3 * 4));
    CHECK(t1.at(1000, 4).x == doctest::Approx(6.5));

    const std::string head = "eta-scenario 1\n";
    CHECK(parse_error("") == "line 1: empty scenario (expected 'eta-scenario 1')");
    CHECK(parse_error("eta-scenario 2\n") == "line 1: unsupported format version 2");
    CHECK(parse_error(head + "box 0 0 1\n") == "line 2: box: expected X0 Y0 X1 Y1");
    CHECK(parse_error(head + "box 0 0 nan 1\n") == "line 2: box: not a finite number");
    CHECK(parse_error(head + "tau -1\n") == "line 2: tau: expected one positive number");
    CHECK(parse_error(head + "\n# c\nobstacle 2 2 1 3\n") == "line 4: obstacle: lower-left must be below and left of upper-right");
    CHECK(parse_error(head + "robot 0 1 1 1 0 3\n") == "line 2: robot: ranges must be positive");
    CHECK(parse_error(head + "robot 0 1 1 1 1 3\nrobot 0 2 2 1 1 3\n") == "line 3: robot: duplicate id 0");
    CHECK(parse_error(head + "robot 0 1 1 1 1 3\ntarget 1 0 1 1 - 2 2\n") == "line 3: target: REQUIRED must be an integer in [1, 255]");
    CHECK(parse_error(head + "robot 0 1 1 1 1 3\ntarget 1 1 1 1 - 2\n") == "line 3: target: expected waypoints as X Y pairs");
    CHECK(parse_error(head + "robot 0 1 1 1 1 3\ntarget 1 1 1 3 2 2 2\n") == "line 3: target: LEAVE must be '-' or a step after APPEAR");
    CHECK(parse_error(head + "frobnicate 1\n") == "line 2: unknown keyword 'frobnicate'");
    CHECK(parse_error(head + "box 0 0 4 4\nrobot 0 5 1 1 1 3\n") == "line 3: robot 0 starts outside the box");
    // The box may come after the robots: the check is at the end, and names the robot's line.
    CHECK(parse_error(head + "robot 9 5 1 1 1 3\nbox 0 0 4 4\n") == "line 2: robot 9 starts outside the box");
    CHECK(parse_error(head + "box 0 0 4 4\nobstacle 1 1 2 2\nrobot 0 1.5 1.5 1 1 3\n") ==
          "line 4: robot 0 starts inside the obstacle of line 3");
    CHECK(parse_error(head + "box 0 0 4 4\nrobot 0 1 1 1 1 3\n\ntarget 1 1 1 1 - 2 2 5 5\n") ==
          "line 5: target 1 has a waypoint outside the box");
    CHECK(parse_error(head) == "no robot");
  }

  TEST_CASE("medium: the port contract (frames visible after the phase boundary)") {
    static Medium medium(2, 1, LossModel{}, Rect2d{{0, 0}, {10, 10}});
    medium.place(0, 10, {0, 0}, 5);
    medium.place(1, 11, {1, 0}, 5);
    eta::test::PortPair pair{medium.radio(0), medium.radio(1)};
    pair.id_a = 10;
    pair.id_b = 11;
    pair.settle = [](void* m) { static_cast<Medium*>(m)->advance(); };
    pair.settle_ctx = &medium;
    eta::test::check_port_contract(pair);
  }

  TEST_CASE("medium: loss decisions depend on (seed, sender, receiver, counter), not on the order of sends") {
    LossModel lossy;
    REQUIRE(parse_loss("bernoulli:0.5", lossy) == "");
    REQUIRE(parse_loss("dup:0.1", lossy) == "");
    REQUIRE(parse_loss("corrupt:0.1", lossy) == "");
    REQUIRE(parse_loss("delay:0.2", lossy) == "");
    const Rect2d box{{0, 0}, {10, 10}};
    Medium a(3, 42, lossy, box), b(3, 42, lossy, box);
    for (std::size_t i = 0; i < 3; ++i) {
      a.place(i, static_cast<std::uint16_t>(i), {static_cast<double>(i), 0}, 5);
      b.place(i, static_cast<std::uint16_t>(i), {static_cast<double>(i), 0}, 5);
    }
    std::uint8_t f[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    for (int round = 0; round < 200; ++round) {
      for (int i = 0; i < 3; ++i) (void)a.radio(static_cast<std::size_t>(i)).ops->send(a.radio(static_cast<std::size_t>(i)).ctx, eta::port::kBroadcastId, f, 8);
      for (int i = 2; i >= 0; --i) (void)b.radio(static_cast<std::size_t>(i)).ops->send(b.radio(static_cast<std::size_t>(i)).ctx, eta::port::kBroadcastId, f, 8);
      a.advance();
      b.advance();
    }
    CHECK(a.hash() == b.hash());
    const LinkStats t = a.total();
    CHECK(t.sent == 200 * 6);
    CHECK(static_cast<double>(t.lost) > 0.4 * static_cast<double>(t.sent));
    CHECK(static_cast<double>(t.lost) < 0.6 * static_cast<double>(t.sent));
    CHECK(t.duplicated > 0);
    CHECK(t.corrupted > 0);
    CHECK(t.delayed > 0);
    Medium c(3, 43, lossy, box);
    for (std::size_t i = 0; i < 3; ++i) c.place(i, static_cast<std::uint16_t>(i), {static_cast<double>(i), 0}, 5);
    for (int round = 0; round < 200; ++round) {
      for (std::size_t i = 0; i < 3; ++i) (void)c.radio(i).ops->send(c.radio(i).ctx, eta::port::kBroadcastId, f, 8);
      c.advance();
    }
    CHECK(c.hash() != a.hash());
  }

  TEST_CASE("medium: Gilbert-Elliott bursts lose frames in longer runs than Bernoulli at the same rate") {
    const Rect2d box{{0, 0}, {10, 10}};
    auto mean_run = [&](const std::string& spec, double& rate) {
      LossModel m;
      REQUIRE(parse_loss(spec, m) == "");
      Medium md(2, 7, m, box);
      md.place(0, 0, {0, 0}, 5);
      md.place(1, 1, {1, 0}, 5);
      std::uint8_t f[4] = {9, 9, 9, 9}, buf[16];
      int runs = 0, lost = 0, run = 0;
      const int n = 20000;
      for (int k = 0; k < n; ++k) {
        (void)md.radio(0).ops->send(md.radio(0).ctx, 1, f, 4);
        md.advance();
        eta::port::RxMeta meta{};
        const bool got = md.radio(1).ops->recv(md.radio(1).ctx, buf, sizeof buf, &meta) > 0;
        while (md.radio(1).ops->recv(md.radio(1).ctx, buf, sizeof buf, &meta) > 0) {
        }
        if (!got) {
          ++lost;
          if (run++ == 0) ++runs;
        } else {
          run = 0;
        }
      }
      rate = static_cast<double>(lost) / n;
      return runs > 0 ? static_cast<double>(lost) / runs : 0.0;
    };
    double rb = 0, rg = 0;
    const double bern = mean_run("bernoulli:0.25", rb);
    const double burst = mean_run("burst:0.05,0.15", rg);  // stationary bad share 0.25
    CHECK(rb == doctest::Approx(0.25).epsilon(0.1));
    CHECK(rg == doctest::Approx(0.25).epsilon(0.2));
    CHECK(burst > 3 * bern);
    LossModel m;
    CHECK(parse_loss("bernoulli:1.5", m) != "");
    CHECK(parse_loss("burst:0.1", m) == "burst: expected PGB,PBG[,LOSS_BAD]");
    CHECK(parse_loss("partition:3-1", m) == "partition: expected A-B with 0 <= A <= B");
    CHECK(parse_loss("gremlins:0.1", m).find("unknown loss model 'gremlins'") == 0);
  }

  TEST_CASE("simulation: no invariant violation with no loss, 50% loss and all links cut, and deterministic traces") {
    Scenario s;
    REQUIRE(parse_scenario(kSmall, s) == "");
    SimOptions o;
    o.steps = 2;
    o.eta_nodes = 60;
    o.cgo_nodes = 60;
    for (Method m : {Method::Int, Method::Dir, Method::IntDir, Method::IntDirTgt, Method::Cgo}) {
      CAPTURE(method_name(m));
      MethodResult r1, r2;
      REQUIRE(run_method(s, m, o, r1) == "");
      REQUIRE(run_method(s, m, o, r2) == "");
      CHECK(r1.violations == 0);
      CHECK(r1.trace_hash == r2.trace_hash);
      REQUIRE(r1.steps.size() == 2);
      CHECK(r1.steps[0].known >= 1);
      if (m != Method::Cgo) {
        CHECK(r1.frames_per_robot_period > 0);
        CHECK(r1.max_frame_bytes <= eta::kMtu);
      }
    }
    SimOptions lossy = o;
    REQUIRE(parse_loss("bernoulli:0.5", lossy.loss) == "");
    MethodResult a, b, c;
    REQUIRE(run_method(s, Method::IntDirTgt, lossy, a) == "");
    CHECK(a.violations == 0);
    CHECK(a.link_total.lost > 0);
    lossy.seed = 2;
    REQUIRE(run_method(s, Method::IntDirTgt, lossy, b) == "");
    CHECK(b.violations == 0);
    CHECK(a.trace_hash != b.trace_hash);
    SimOptions cut = o;
    REQUIRE(parse_loss("bernoulli:1", cut.loss) == "");
    REQUIRE(run_method(s, Method::IntDirTgt, cut, c) == "");
    CHECK(c.violations == 0);
    CHECK(c.link_total.delivered == 0);
  }

  TEST_CASE("the known ceiling: the target-periods some robot could sense, never fewer than a run knows") {
    // The distance to an L1 disc: inside, off a corner along an axis, off an edge, off a corner.
    CHECK(dist_to_l1_disc({1, 0.5}, {0, 0}, 2) == 0.0);
    CHECK(dist_to_l1_disc({5, 0}, {0, 0}, 2) == doctest::Approx(3.0));
    CHECK(dist_to_l1_disc({3, 3}, {1, 1}, 2) == doctest::Approx(std::sqrt(2.0)));
    CHECK(dist_to_l1_disc({-5, 1}, {0, 0}, 2) == doctest::Approx(std::hypot(3.0, 1.0)));
    CHECK(dist_to_l1_disc({0, -4}, {0, 0}, 0) == doctest::Approx(4.0));
    // One robot 1 m per period from a still target 5 m away, sensing 1 m: it can sense it from
    // step 5 on (4 periods of motion), so 4 of steps 1..8; a target that leaves before step 5
    // never counts.
    Scenario far;
    REQUIRE(parse_scenario("eta-scenario 1\nbox -10 -10 10 10\ntau 1\nk 4\nrobot 0 0 0 1 1 3\n"
                           "target 1 1 0 1 - 5 0\ntarget 2 1 0 1 5 0 5\n",
                           far) == "");
    CHECK(reachable_target_periods(far, 8) == 4);
    CHECK(reachable_target_periods(far, 4) == 0);
    // Generated worlds: no method knows more than the ceiling, which is at most the target-periods.
    for (const char* spec : {"random:3", "random:7:layout=clustered"}) {
      CAPTURE(spec);
      Scenario s;
      REQUIRE(load_scenario_arg(spec, s) == "");
      SimOptions o;
      o.steps = 6;
      long periods = 0, known = 0;
      for (int step = 1; step <= o.steps; ++step) {
        for (const auto& t : s.targets) periods += t.exists(step) ? 1 : 0;
      }
      const long ceiling = reachable_target_periods(s, o.steps);
      CHECK(ceiling <= periods);
      for (Method m : {Method::IntDirTgt, Method::Cgo}) {
        MethodResult r;
        REQUIRE(run_method(s, m, o, r) == "");
        known = 0;
        for (const StepRecord& st : r.steps) known += st.known;
        CHECK(known <= ceiling);
      }
      CHECK(ceiling > 0);
    }
  }

  TEST_CASE("CGO: a group of ETA_MAX_ROBOTS robots is one MILP and one that does not fit is a warning and a marked step and a status") {
    Scenario s;
    REQUIRE(load_scenario(std::string(ETA_SCENARIO_DIR) + "/cluster16.scn", s) == "");
    REQUIRE(s.robots.size() == 16);  // ETA_MAX_ROBOTS by default
    REQUIRE(s.robots.size() <= eta::kMaxRobots);
    SimOptions o;
    o.steps = 1;
    o.cgo_nodes = 20;
    MethodResult r;
    REQUIRE(run_method(s, Method::Cgo, o, r) == "");
    REQUIRE(r.solves.size() == 1);  // one communication group
    const GroupSolve& g = r.solves[0];
    CHECK(g.robots == 16);
    CHECK(eta::milp::has_solution(g.status));
    CHECK(g.rows > 3072);  // more than the memory CGO had before it was sized by formulation_size()
    CHECK(r.warnings.empty());
    CHECK(r.steps[0].unsolved == 0);
    int moved = 0;
    for (std::size_t i = 0; i < s.robots.size(); ++i) moved += std::memcmp(&r.steps[0].before[i], &r.steps[0].after[i], sizeof(Point2d)) != 0;
    CHECK(moved > 0);
    CHECK(r.plan_us.size() == 1);  // per period

    // A central computer with less memory: the group does not fit, and every report says so.
    o.cgo_rows = static_cast<std::uint32_t>(g.rows) - 1;
    MethodResult small;
    REQUIRE(run_method(s, Method::Cgo, o, small) == "");
    REQUIRE(small.solves.size() == 1);
    CHECK(small.solves[0].status == eta::milp::MilpStatus::CapacityExceeded);
    CHECK(small.steps[0].unsolved == 1);
    REQUIRE(small.warnings.size() == 1);
    CHECK(small.warnings[0].find("capacity_exceeded") != std::string::npos);
    CHECK(small.warnings[0].find("16 robots") != std::string::npos);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      CHECK(std::memcmp(&small.steps[0].before[i], &small.steps[0].after[i], sizeof(Point2d)) == 0);
    }
    RunReport rep;
    rep.scenario = &s;
    rep.options = o;
    rep.methods.push_back(small);
    std::ostringstream tables, json, warnings;
    print_tables(rep, tables);
    write_json(rep, json);
    CHECK(print_warnings(rep, "eta_sim", warnings) == 1);
    CHECK(tables.str().find("/2*") != std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(json.str());
    CHECK(j["methods"][0]["unsolved"] == nlohmann::json::array({1}));
    CHECK(j["methods"][0]["solves"][0]["status"] == "capacity_exceeded");
    CHECK(j["partial"] == false);
    CHECK(warnings.str().rfind("eta_sim: warning: CGO step 1 group 0 (16 robots): capacity_exceeded", 0) == 0);
  }

  TEST_CASE("random scenarios: valid for every seed and deterministic and their options are checked") {
    int clustered = 0, spread = 0, with_obstacles = 0, pairs = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      Scenario a, b;
      REQUIRE(load_scenario_arg("random:" + std::to_string(seed), a) == "");
      REQUIRE(load_scenario_arg("random:" + std::to_string(seed), b) == "");
      CHECK(format_scenario(a) == format_scenario(b));
      Scenario back;  // the parser's own validation: in the box, outside obstacles, paths, ids
      CHECK(parse_scenario(format_scenario(a), back) == "");
      CHECK(a.robots.size() >= 8);
      CHECK(a.robots.size() <= 12);
      CHECK(a.targets.size() >= 4);
      CHECK(a.targets.size() <= 10);
      CHECK(a.obstacles.size() <= 3);
      double xmax = 0, ymax = 0;
      for (const auto& r : a.robots) {
        xmax = std::max(xmax, r.start.x);
        ymax = std::max(ymax, r.start.y);
        for (const auto& o : a.obstacles) CHECK_FALSE(o.interior_contains(r.start));
      }
      (xmax <= 4 && ymax <= 4 ? clustered : spread) += 1;
      with_obstacles += a.obstacles.empty() ? 0 : 1;
      for (const auto& t : a.targets) pairs += t.required == 2 ? 1 : 0;
    }
    CHECK(clustered >= 5);  // both start layouts, obstacles and two-robot targets all occur
    CHECK(spread >= 5);
    CHECK(with_obstacles >= 10);
    CHECK(pairs >= 5);
    Scenario s;
    REQUIRE(load_scenario_arg("random:3:robots=16,width=20,height=20,obstacles=2,targets=6,layout=spread,required=1", s) == "");
    CHECK(s.robots.size() == 16);
    CHECK(s.obstacles.size() == 2);
    CHECK(s.targets.size() == 6);
    CHECK(s.box.hi.x == 20);
    CHECK(load_scenario_arg("random:x", s).find("decimal seed") != std::string::npos);
    CHECK(load_scenario_arg("random:1:robots=-2", s).find("unknown key or bad value") != std::string::npos);
    CHECK(load_scenario_arg("random:1:layout=ring", s).find("clustered or spread") != std::string::npos);
    CHECK(load_scenario_arg("random:1:colour=3", s).find("unknown key") != std::string::npos);
    CHECK(load_scenario_arg("random:1:width=2", s).find("[6, 1000]") != std::string::npos);
    // Worlds past the planners' stores (the world-stress suite): many targets that come and go,
    // more obstacles and explored squares than a planner holds.
    REQUIRE(load_scenario_arg("random:4:robots=20,width=40,height=40,obstacles=40,targets=60,explored=40,churn=1", s) == "");
    CHECK(s.targets.size() == 60);
    CHECK(s.obstacles.size() > 20);  // more than the default ETA_MAX_OBSTACLES (16) holds
    CHECK(s.explored.size() == 40);
    int leave = 0;
    for (const auto& t : s.targets) leave += t.leave > t.appear ? 1 : 0;
    CHECK(leave == 60);
    Scenario back;
    CHECK(parse_scenario(format_scenario(s), back) == "");
    CHECK(format_scenario(back) == format_scenario(s));
    CHECK(load_scenario_arg("random:1:targets=256", s).find("[0, 255]") != std::string::npos);
    CHECK(load_scenario_arg("random:1:churn=2", s).find("unknown key or bad value") != std::string::npos);
  }

  TEST_CASE("JSON: names with quotes, backslashes and control characters come out escaped and read back") {
    Scenario sc;
    REQUIRE(load_scenario_arg("paper", sc) == "");
    sc.name = "my \"odd\" \\ file\t\x01.scn";
    SimOptions o;
    o.steps = 1;
    MethodResult m;
    REQUIRE(run_method(sc, Method::IntDirTgt, o, m) == "");
    RunReport rep;
    rep.scenario = &sc;
    rep.options = o;
    rep.loss_spec = "none";
    rep.methods.push_back(m);
    std::ostringstream json;
    write_json(rep, json);
    const nlohmann::json j = nlohmann::json::parse(json.str());
    CHECK(j["scenario"] == sc.name);
    CHECK(j["methods"][0]["overflow"]["total"] == 0);
    CHECK(j["methods"][0]["partial"] == false);
  }

  TEST_CASE("ETA solves: plan() and the re-solves of update() are rows told apart by round") {
    Scenario s;
    REQUIRE(parse_scenario(kSmall, s) == "");
    SimOptions o;
    o.steps = 2;
    o.rounds = 2;
    MethodResult r;
    REQUIRE(run_method(s, Method::Int, o, r) == "");  // Intentions: an update() that may change the plan re-solves
    int rounds[3] = {};
    for (const GroupSolve& g : r.solves) {
      REQUIRE(g.round >= 0);
      REQUIRE(g.round <= 2);
      ++rounds[g.round];
      CHECK(eta::milp::has_solution(g.status));
    }
    const int calls = static_cast<int>(s.robots.size()) * o.steps;
    CHECK(rounds[0] == calls);
    CHECK(rounds[1] == calls);
    // From the second round on robots change their plans by turns: in round 2 those with an even id.
    int even = 0;
    for (const auto& q : s.robots) even += q.id % 2 == 0 ? 1 : 0;
    CHECK(rounds[2] == even * o.steps);
    CHECK(r.warnings.empty());
    MethodResult d;
    REQUIRE(run_method(s, Method::Dir, o, d) == "");  // Directives: update() only compares
    for (const GroupSolve& g : d.solves) CHECK(g.round == 0);
  }

  TEST_CASE("faults: crash, restart, silence, a skewed round: safety always, the rest goes on, stale data expires") {
    Scenario s;
    REQUIRE(parse_scenario(kSmall, s) == "");
    SimOptions o;
    o.steps = 4;
    o.eta_nodes = 40;
    Fault f;
    CHECK(parse_fault("crash:1@2", f) == "");
    CHECK(f.kind == Fault::Crash);
    CHECK(f.robot == 1);
    CHECK(f.step == 2);
    CHECK(parse_fault("skew:2@3", f) == "fault: skew takes no step (skew:ID)");
    CHECK(parse_fault("melt:1@2", f) == "unknown fault 'melt' (crash, restart, silent, skew)");
    CHECK(parse_fault("crash:x@2", f) == "fault: bad robot id in 'crash:x@2'");
    CHECK(parse_fault("restart:1", f) == "fault: expected restart:ID@STEP");

    // One run of the target-assignment mode with one fault.
    auto with_fault = [&](const char* spec) {
      SimOptions fo = o;
      Fault ff;
      REQUIRE(parse_fault(spec, ff) == "");
      fo.faults.push_back(ff);
      MethodResult r;
      REQUIRE(run_method(s, Method::IntDirTgt, fo, r) == "");
      CHECK(r.violations == 0);
      return r;
    };
    auto heard_from = [](const MethodResult& r, std::uint16_t id) {
      std::uint64_t delivered = 0;
      for (const auto& [link, st] : r.links) delivered += link.first == id ? st.delivered : 0;
      return delivered;
    };
    // A crash: the robot stops where it is; the others keep planning, nobody violates anything.
    const MethodResult rc = with_fault("crash:1@2");
    for (std::size_t k = 1; k < rc.steps.size(); ++k) {
      CHECK(rc.steps[k].after[1].x == rc.steps[k].before[1].x);
      CHECK(rc.steps[k].after[1].y == rc.steps[k].before[1].y);
    }
    int covered = 0;
    for (const auto& st : rc.steps) covered += st.covered;
    CHECK(covered >= 1);
    // Nothing from a robot crashed from the start, or silent, reaches anybody.
    CHECK(heard_from(with_fault("crash:1@1"), 1) == 0);
    CHECK(heard_from(with_fault("silent:0@1"), 0) == 0);
    // A restart with empty knowledge at step 3: safe, and it talks again.
    CHECK(heard_from(with_fault("restart:2@3"), 2) > 0);
    // A partition that splits the group in steps 1-2 and heals: safe, and links carry frames again.
    SimOptions part = o;
    REQUIRE(parse_loss("partition:1-2", part.loss) == "");
    MethodResult rp;
    REQUIRE(run_method(s, Method::IntDirTgt, part, rp) == "");
    CHECK(rp.violations == 0);
    CHECK(rp.link_total.delivered > 0);
    // A round off by one: everybody drops its frames as stale (and it theirs), nothing unsafe.
    const MethodResult rk = with_fault("skew:0");
    CHECK(rk.frames_dropped[static_cast<std::size_t>(eta::wire::Drop::Stale)] > 0);
  }

  TEST_CASE("the picture of a step has the environment, obstacles, robots, targets and links") {
    Scenario s;
    REQUIRE(parse_scenario(kSmall, s) == "");
    SimOptions o;
    o.steps = 1;
    o.eta_nodes = 40;
    MethodResult r;
    REQUIRE(run_method(s, Method::IntDirTgt, o, r) == "");
    const std::string svg = step_svg(s, r, 0);
    auto count = [&](const std::string& needle) {
      std::size_t n = 0;
      for (std::size_t at = svg.find(needle); at != std::string::npos; at = svg.find(needle, at + 1)) ++n;
      return n;
    };
    CHECK(svg.rfind("<?xml", 0) == 0);
    CHECK(count("<svg ") == 1);
    CHECK(count("</svg>") == 1);
    CHECK(count("id=\"environment\"") == 1);
    CHECK(count("class=\"obstacle\"") == 1);
    CHECK(count("class=\"robot\"") == 3);
    CHECK(count("class=\"sensing\"") == 3);
    CHECK(count("class=\"comm\"") == 3);
    CHECK(count("class=\"target\"") == 2);
    CHECK(count("class=\"link\"") >= 1);
  }
}
