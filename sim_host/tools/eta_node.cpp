// eta_node: one robot of a team as its own process, over a real port (UDP or Cyclone DDS).
// Ground truth comes from the shared scenario file: every node computes the targets' motion
// and its own sensing and motion from it (see eta/sim/team.hpp); nothing but eta frames
// crosses the network. Runs the planner's period loop on the schedule of team.hpp.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "eta/port/posix_udp.hpp"
#include "eta/sim/run_guard.hpp"
#include "eta/sim/team.hpp"
#include "eta/sim/truth.hpp"
#include "tool_support.hpp"
#if ETA_HAVE_CYCLONEDDS
#include "eta/port/cyclonedds.hpp"
#endif

namespace {


int fail(const std::string& what, int code = 2) {
  std::cerr << "eta_node: " << what << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace eta::sim;
  install_run_guard("eta_node", false);  // SIGTERM ends a node at once (its log is written per step)
  using tools::monotonic_us;
  using tools::to_long;
  long id = -1, discovery_ms = 20000;
  long long start_us = -1;
  std::string log_file;
  tools::TeamFlags flags;
  cli::CommandLine cl("eta_node", "eta_node: one robot of a team, planning over a real port (eta_team starts one per robot)");
  cl.integer("--id", &id, 0, 65534, "this robot's id (one of the scenario's robots; required)", "an integer");
  cl.value("--start-us", "period 1 starts at CLOCK_MONOTONIC time T [us]; without it the node prints 'READY ID' when its "
           "port is up and reads 'START T' from stdin",
           "--start-us needs a non-negative integer", [&start_us](const std::string& v) {
             long n = 0;
             if (!tools::to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return std::string("--start-us needs a non-negative integer");
             start_us = n;
             return std::string();
           }, "T");
  cl.integer("--discovery-timeout-ms", &discovery_ms, 1, 600000,
             "DDS: wait at most T for every peer to match (default 20000); configure Cyclone DDS with CYCLONEDDS_URI");
  cl.text("--log", &log_file, "the node's log (default: node<ID>.log)", "--log needs a file", "FILE");
  tools::add_team_options(cl, flags);
  cl.footer("With --lockstep the node closes each phase only when the launcher says so: it prints 'DONE STEP K SENT' "
            "(frames sent so far) and reads 'GO STEP K ID:N ...' (each robot's frames sent so far), then waits until "
            "those have all arrived.");
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  const std::string inconsistent = tools::check_team_flags(flags);
  if (!inconsistent.empty()) return cl.error(inconsistent);
  const SimOptions& opt = flags.opt;
  const long udp_base = flags.udp_base, dds_domain = flags.dds_domain, period_ms = flags.period_ms;
  if (id < 0) return fail("--id is required (see --help)");
  if (flags.port == "m4") return fail("--port m4 runs firmware images, not nodes: use eta_team --port m4");
  const Method method = flags.method_id;
  Scenario sc;
  const std::string err = load_scenario_arg(flags.scenario, sc);
  if (!err.empty()) return fail("scenario " + err);
  std::size_t self = 0;
  while (self < sc.robots.size() && sc.robots[self].id != id) ++self;
  if (self == sc.robots.size()) return fail("robot " + std::to_string(id) + " is not in the scenario");
  if (udp_base + static_cast<long>(sc.robots.size()) > 65535) return fail("--udp-base leaves no room for the team's ports");
  if (log_file.empty()) log_file = "node" + std::to_string(id) + ".log";
  const auto me = static_cast<std::uint16_t>(id);

  // The port.
  eta::port::Radio radio{nullptr, nullptr};
  eta::port::UdpPort udp;
#if ETA_HAVE_CYCLONEDDS
  eta::port::DdsPort dds;
#endif
  if (flags.port == "udp") {
    udp.self = eta::port::UdpEndpoint{me, eta::port::kIpv4Loopback, static_cast<std::uint16_t>(udp_base + static_cast<long>(self))};
    for (std::size_t j = 0; j < sc.robots.size(); ++j) {
      const eta::port::UdpEndpoint e{sc.robots[j].id, eta::port::kIpv4Loopback, static_cast<std::uint16_t>(udp_base + static_cast<long>(j))};
      if (eta::port::udp_add_peer(udp, e) != eta::Status::Ok) return fail("the team does not fit the UDP port's peer table");
    }
    radio = eta::port::udp_radio(udp);
    if (radio.ops->init(radio.ctx) != eta::Status::Ok) {
      return fail("cannot bind 127.0.0.1:" + std::to_string(udp.self.udp_port) + " (errno " + std::to_string(udp.stats.last_errno) + ")", 1);
    }
    std::cerr << "eta_node " << id << ": udp port 127.0.0.1:" << udp.self.udp_port << ", " << udp.peer_count
              << " team members, port context " << sizeof udp << " bytes\n";
  } else {
#if ETA_HAVE_CYCLONEDDS
    dds.self_id = me;
    dds.domain_id = static_cast<std::uint32_t>(dds_domain);
    radio = eta::port::dds_radio(dds);
    if (radio.ops->init(radio.ctx) != eta::Status::Ok) {
      return fail("Cyclone DDS refused to start (code " + std::to_string(dds.stats.last_error) + ")", 1);
    }
    // Best effort: wait until every peer has matched both ways before the first frame.
    const std::uint64_t give_up = monotonic_us() + static_cast<std::uint64_t>(discovery_ms) * 1000u;
    const auto want = static_cast<std::int32_t>(sc.robots.size() - 1);
    while (eta::port::cyclonedds_matched(dds) < want) {
      if (monotonic_us() > give_up) {
        return fail("DDS discovery: " + std::to_string(eta::port::cyclonedds_matched(dds)) + " of " + std::to_string(want) +
                        " peers matched in " + std::to_string(discovery_ms) + " ms", 1);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::cerr << "eta_node " << id << ": dds domain " << dds_domain << ", " << want << " peers matched, port context " << sizeof dds
              << " bytes\n";
#else
    return fail("this build has no Cyclone DDS port (install cyclonedds-dev and cyclonedds-tools, reconfigure)");
#endif
  }

  if (start_us < 0) {
    std::cout << "READY " << id << std::endl;
    std::string word;
    long long t = -1;
    if (!(std::cin >> word >> t) || word != "START" || t < 0) return fail("expected 'START T' on stdin", 1);
    std::getline(std::cin, word);  // the rest of the START line: lock step reads lines after it
    start_us = t;
  }
  std::ofstream log(log_file);
  if (!log) return fail("cannot write " + log_file, 1);

  Truth tr(sc);
  const auto mem = std::make_unique<RobotMemory>();
  eta::planner::PlannerCore planner(mem->view());
  PhaseRadio phases(radio, flags.range_gate);
  phases.set_links(opt.loss, opt.seed, me);
  if (planner.init(phases.radio(), planner_settings(sc, method, opt)) != eta::Status::Ok) return fail("planner init failed", 1);

  const Schedule sched{static_cast<std::uint64_t>(start_us), static_cast<std::uint64_t>(period_ms) * 1000u, opt.rounds};
  auto wait_until = [&phases](std::uint64_t t) {
    for (;;) {
      phases.poll();
      const std::uint64_t now = monotonic_us();
      if (now >= t) return;
      const std::uint64_t left = t - now;
      std::this_thread::sleep_for(std::chrono::microseconds(left < 1000 ? left : 1000));
    }
  };
  // Closes phase k of period step: in real time at its boundary; in lock step when eta_team
  // says every node is done with it, and this node has each robot's frames of it.
  auto close_phase = [&](int step, int k) -> std::string {
    if (!flags.lockstep) {
      wait_until(sched.boundary(step, k));
      phases.release(sched.boundary(step, k));
      return "";
    }
    char where[96];  // this period's true position (exact, %a), which the launcher relays to every node's range gate
    std::snprintf(where, sizeof where, "%a %a", tr.pos[self].x, tr.pos[self].y);
    std::cout << "DONE " << step << ' ' << k << ' ' << phases.stats().sent << ' ' << where << std::endl;
    std::string line;
    if (!std::getline(std::cin, line)) return "lockstep: the launcher went away";
    std::istringstream is(line);
    std::string word, pair;
    int s2 = 0, k2 = 0;
    if (!(is >> word >> s2 >> k2) || word != "GO" || s2 != step || k2 != k) return "lockstep: expected 'GO " +
        std::to_string(step) + " " + std::to_string(k) + " ...', got '" + line + "'";
    PhaseRadio::Counts sent;
    std::vector<PhaseRadio::Position> exact;
    std::string x, y;
    while (is >> pair >> x >> y) {  // ID:SENT X Y
      const auto colon = pair.find(':');
      long id_of = 0, n = 0;
      char* ex = nullptr;
      char* ey = nullptr;
      const double px = std::strtod(x.c_str(), &ex), py = std::strtod(y.c_str(), &ey);
      std::size_t j = 0;
      if (colon == std::string::npos || !to_long(pair.substr(0, colon), 0, 65534, id_of) ||
          !to_long(pair.substr(colon + 1), 0, 0x7FFFFFFFFFFFFFFFL, n) || *ex != '\0' || *ey != '\0') {
        return "lockstep: bad count '" + pair + " " + x + " " + y + "'";
      }
      while (j < sc.robots.size() && sc.robots[j].id != id_of) ++j;
      if (j == sc.robots.size()) return "lockstep: robot " + std::to_string(id_of) + " is not in the scenario";
      sent[static_cast<std::uint16_t>(id_of)] = static_cast<std::uint64_t>(n);
      exact.push_back(PhaseRadio::Position{static_cast<std::uint16_t>(id_of), px, py, sc.robots[j].comm});
    }
    const std::uint64_t give_up = monotonic_us() + 30000000u;
    while (!phases.release_counts(sent, exact)) {
      if (monotonic_us() > give_up) return "lockstep: frames of step " + std::to_string(step) + " phase " + std::to_string(k) +
                                           " still missing after 30 s (lost on the network?)";
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return "";
  };
  log << format_node_header(me, method_name(method), opt.steps, opt.rounds) << std::flush;
  std::uint64_t delivered = 0;
  for (int step = 1; step <= opt.steps; ++step) {
    const std::uint64_t asserts_before = assert_count();
    NodeStep rec;
    rec.step = step;
    if (!flags.lockstep) wait_until(sched.period_start(step));
    rec.before = tr.pos[self];
    std::vector<bool> known(sc.targets.size(), false);
    const std::string e = begin_robot_period(tr, self, step, static_cast<std::uint16_t>(step), planner, known);
    if (!e.empty()) return fail(e, 1);
    for (std::size_t k = 0; k < known.size(); ++k) {
      if (known[k]) rec.sensed.push_back(static_cast<int>(k));
    }
    phases.begin_period(static_cast<std::uint16_t>(step), rec.before.x, rec.before.y, sc.robots[self].comm);
    // A phase that is not Ok goes to this node's log on stderr (the period goes on).
    auto phase = [&](const char* what, eta::Status st) {
      if (st != eta::Status::Ok) std::cerr << "eta_node " << me << ": step " << step << " " << what << ": " << eta::to_string(st) << "\n";
    };
    phase("share", planner.share());
    if (!flags.lockstep && monotonic_us() > sched.boundary(step, 0)) ++rec.deadline_misses;
    const std::uint32_t solves0 = planner.telemetry().solves, failed0 = solves_without_answer(planner.telemetry());
    for (int k = 0; k <= opt.rounds; ++k) {
      const std::string le = close_phase(step, k);
      if (!le.empty()) return fail(le, 1);
      (void)planner.receive();
      const std::uint64_t t0 = monotonic_us();
      phase(k == 0 ? "plan" : "update", k == 0 ? planner.plan() : planner.update());
      rec.plan_us += static_cast<double>(monotonic_us() - t0);
      if (k < opt.rounds) phase("exchange", planner.exchange());
      if (!flags.lockstep && monotonic_us() > sched.due(step, k)) ++rec.deadline_misses;
    }
    rec.unsolved = static_cast<int>(solves_without_answer(planner.telemetry()) - failed0);
    rec.last_status = planner.telemetry().solves != solves0 ? eta::milp::to_string(planner.info().status) : "-";
    const Point2d plan = to_double(planner.next_position());
    rec.blocked = !tr.move(self, plan);
    if (tr.paths_overfull) return fail("ground truth: more obstacles within the robot's reach than the path search holds", 1);
    rec.violations = tr.violations(self, rec.before);
    tr.mark_explored(self);
    rec.after = tr.pos[self];
    for (std::uint8_t c : planner.claims()) rec.claims.push_back(c);
    rec.frames_in = static_cast<std::uint32_t>(phases.stats().delivered - delivered);
    delivered = phases.stats().delivered;
    // Stopped (run_guard.hpp): the log keeps the finished steps (a step an assert fired in is
    // not logged); the launcher sees the exit status.
    const StopReason stop = stop_requested();
    if (stop == StopReason::None || assert_count() == asserts_before) log << format_node_step(rec) << std::flush;
    if (stop != StopReason::None) {
      return fail("robot " + std::to_string(me) + " stopped in step " + std::to_string(step) + " (" +
                      (stop == StopReason::Assert ? "assert: " + first_assert() : std::string(to_string(stop))) +
                      "); its log holds the finished steps",
                  kExitStopped);
    }
  }
  NodeLog totals;
  const auto& t = planner.telemetry();
  totals.frames_sent = t.frames_sent;
  totals.bytes_sent = t.bytes_sent;
  for (std::size_t d = 0; d < static_cast<std::size_t>(eta::wire::Drop::kCount); ++d) totals.dropped[d] = t.dropped[d];
  totals.max_frame = phases.stats().max_sent;
  totals.out_of_range = phases.stats().out_of_range;
  totals.no_state = phases.stats().no_state;
  totals.port_errors = phases.stats().port_errors;
  totals.overflow = phases.stats().overflow;
  log << format_node_footer(totals) << std::flush;
#if ETA_HAVE_CYCLONEDDS
  eta::port::cyclonedds_close(dds);
#endif
  eta::port::udp_close(udp);
  return 0;
}
