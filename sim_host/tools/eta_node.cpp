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

using eta::sim::tools::monotonic_us;
using eta::sim::tools::to_long;

int fail(const std::string& what, int code = 2) {
  std::cerr << "eta_node: " << what << "\n";
  return code;
}

/// What the command line says.
struct NodeArgs {
  long id = -1, discovery_ms = 20000;
  long long start_us = -1;  ///< -1: READY, then START T from stdin
  std::string log_file;
  eta::sim::tools::TeamFlags flags;
};

/// Parses the command line into a. @return -1 to go on, else the exit code.
int parse_node_args(int argc, char** argv, NodeArgs& a) {
  using namespace eta::sim;
  cli::CommandLine cl("eta_node", "eta_node: one robot of a team, planning over a real port (eta_team starts one per robot)");
  cl.integer("--id", &a.id, 0, 65534, "this robot's id (one of the scenario's robots; required)", "an integer");
  cl.value("--start-us", "period 1 starts at CLOCK_MONOTONIC time T [us]; without it the node prints 'READY ID' when its "
           "port is up and reads 'START T' from stdin",
           "--start-us needs a non-negative integer", [&a](const std::string& v) {
             long n = 0;
             if (!to_long(v, 0, 0x7FFFFFFFFFFFFFFFL, n)) return std::string("--start-us needs a non-negative integer");
             a.start_us = n;
             return std::string();
           }, "T");
  cl.integer("--discovery-timeout-ms", &a.discovery_ms, 1, 600000,
             "DDS: wait at most T for every peer to match (default 20000); configure Cyclone DDS with CYCLONEDDS_URI");
  cl.text("--log", &a.log_file, "the node's log (default: node<ID>.log)", "--log needs a file", "FILE");
  tools::add_team_options(cl, a.flags);
  cl.footer("With --lockstep the node closes each phase only when the launcher says so: it prints 'DONE STEP K SENT' "
            "(frames sent so far) and reads 'GO STEP K ID:N ...' (each robot's frames sent so far), then waits until "
            "those have all arrived.");
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  const std::string inconsistent = tools::check_team_flags(a.flags);
  if (!inconsistent.empty()) return cl.error(inconsistent);
  if (a.id < 0) return fail("--id is required (see --help)");
  if (a.flags.port == "m4") return fail("--port m4 runs firmware images, not nodes: use eta_team --port m4");
  return -1;
}

/// The robot's network port: UDP on loopback or Cyclone DDS. The destructor closes it.
class NodePort {
 public:
  ~NodePort() {
#if ETA_HAVE_CYCLONEDDS
    eta::port::cyclonedds_close(dds_);
#endif
    eta::port::udp_close(udp_);
  }
  /// Opens the port of robot `self` (its scenario index). @return empty, else the error, with
  /// *code the exit code it calls for (2: the configuration, 1: the port failed).
  std::string open(const NodeArgs& a, const eta::sim::Scenario& sc, std::size_t self, int* code) {
    *code = 2;
    const auto me = static_cast<std::uint16_t>(a.id);
    const long udp_base = a.flags.udp_base;
    if (a.flags.port == "udp") {
      udp_.self = eta::port::UdpEndpoint{me, eta::port::kIpv4Loopback, static_cast<std::uint16_t>(udp_base + static_cast<long>(self))};
      for (std::size_t j = 0; j < sc.robots.size(); ++j) {
        const eta::port::UdpEndpoint e{sc.robots[j].id, eta::port::kIpv4Loopback,
                                       static_cast<std::uint16_t>(udp_base + static_cast<long>(j))};
        if (eta::port::udp_add_peer(udp_, e) != eta::Status::Ok) return "the team does not fit the UDP port's peer table";
      }
      radio_ = eta::port::udp_radio(udp_);
      *code = 1;
      if (radio_.ops->init(radio_.ctx) != eta::Status::Ok) {
        return "cannot bind 127.0.0.1:" + std::to_string(udp_.self.udp_port) + " (errno " + std::to_string(udp_.stats.last_errno) + ")";
      }
      std::cerr << "eta_node " << a.id << ": udp port 127.0.0.1:" << udp_.self.udp_port << ", " << udp_.peer_count
                << " team members, port context " << sizeof udp_ << " bytes\n";
      return "";
    }
#if ETA_HAVE_CYCLONEDDS
    dds_.self_id = me;
    dds_.domain_id = static_cast<std::uint32_t>(a.flags.dds_domain);
    dds_.reliable = a.flags.lockstep;  // lock step waits for every frame sent: none may be lost
    radio_ = eta::port::dds_radio(dds_);
    *code = 1;
    if (radio_.ops->init(radio_.ctx) != eta::Status::Ok) {
      return "Cyclone DDS refused to start (code " + std::to_string(dds_.stats.last_error) + ")";
    }
    // Best effort: wait until every peer has matched both ways before the first frame.
    const std::uint64_t give_up = monotonic_us() + static_cast<std::uint64_t>(a.discovery_ms) * 1000u;
    const auto want = static_cast<std::int32_t>(sc.robots.size() - 1);
    while (eta::port::cyclonedds_matched(dds_) < want) {
      if (monotonic_us() > give_up) {
        return "DDS discovery: " + std::to_string(eta::port::cyclonedds_matched(dds_)) + " of " + std::to_string(want) +
               " peers matched in " + std::to_string(a.discovery_ms) + " ms";
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::cerr << "eta_node " << a.id << ": dds domain " << a.flags.dds_domain << ", " << want << " peers matched, port context "
              << sizeof dds_ << " bytes\n";
    return "";
#else
    return "this build has no Cyclone DDS port (install cyclonedds-dev and cyclonedds-tools, reconfigure)";
#endif
  }
  eta::port::Radio radio() const { return radio_; }

 private:
  eta::port::Radio radio_{nullptr, nullptr};
  eta::port::UdpPort udp_;
#if ETA_HAVE_CYCLONEDDS
  eta::port::DdsPort dds_;
#endif
};

/// The robot's periods: its ground truth, planner and phase radio on the team's schedule.
class NodeRun {
 public:
  NodeRun(const NodeArgs& a, const eta::sim::Scenario& sc, std::size_t self, eta::port::Radio radio)
      : a_(a), sc_(sc), self_(self), me_(static_cast<std::uint16_t>(a.id)), tr_(sc), mem_(std::make_unique<eta::sim::RobotMemory>()),
        grid_(std::make_unique<eta::model::ExploredGrid<eta::Scalar, eta::sim::kSimGrid>>()),
        planner_(memory(*mem_, *grid_, eta::sim::planner_settings(sc, a.flags.method_id, a.flags.opt))),
        phases_(radio, a.flags.range_gate),
        sched_{static_cast<std::uint64_t>(a.start_us), static_cast<std::uint64_t>(a.flags.period_ms) * 1000u, a.flags.opt.rounds} {
    phases_.set_links(a.flags.opt.loss, a.flags.opt.seed, me_);
  }

  /// Runs every period, logging each to `log`. @return the exit code (its error printed).
  int run(std::ostream& log) {
    const eta::sim::SimOptions& opt = a_.flags.opt;
    if (planner_.init(phases_.radio(), eta::sim::planner_settings(sc_, a_.flags.method_id, opt)) != eta::Status::Ok) {
      return fail("planner init failed", 1);
    }
    log << eta::sim::format_node_header(me_, eta::sim::method_name(a_.flags.method_id), opt.steps, opt.rounds) << std::flush;
    for (int step = 1; step <= opt.steps; ++step) {
      const int rc = run_step(step, log);
      if (rc >= 0) return rc;
    }
    log << eta::sim::format_node_footer(totals()) << std::flush;
    return 0;
  }

 private:
  /// Polls the radio until CLOCK_MONOTONIC reaches t.
  void wait_until(std::uint64_t t) {
    for (;;) {
      phases_.poll();
      const std::uint64_t now = monotonic_us();
      if (now >= t) return;
      const std::uint64_t left = t - now;
      std::this_thread::sleep_for(std::chrono::microseconds(left < 1000 ? left : 1000));
    }
  }

  /// Closes phase k of period step: in real time at its boundary; in lock step when eta_team
  /// says every node is done with it, and this node has each robot's frames of it.
  /// @return empty, else the error.
  std::string close_phase(int step, int k) {
    if (!a_.flags.lockstep) {
      wait_until(sched_.boundary(step, k));
      phases_.release(sched_.boundary(step, k));
      return "";
    }
    char where[96];  // this period's true position (exact, %a), which the launcher relays to every node's range gate
    std::snprintf(where, sizeof where, "%a %a", tr_.pos[self_].x, tr_.pos[self_].y);
    std::cout << "DONE " << step << ' ' << k << ' ' << phases_.stats().sent << ' ' << where << std::endl;
    std::string line;
    if (!std::getline(std::cin, line)) return "lockstep: the launcher went away";
    eta::sim::PhaseRadio::Counts sent;
    std::vector<eta::sim::PhaseRadio::Position> exact;
    const std::string e = parse_go(line, step, k, sent, exact);
    if (!e.empty()) return e;
    const std::uint64_t give_up = monotonic_us() + 30000000u;
    while (!phases_.release_counts(sent, exact)) {
      if (monotonic_us() > give_up) {
        return "lockstep: frames of step " + std::to_string(step) + " phase " + std::to_string(k) +
               " still missing after 30 s (lost on the network?)";
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return "";
  }

  /// "GO STEP K ID:SENT X Y ...": each robot's frames sent by then and its exact position.
  /// @return empty, else the error.
  std::string parse_go(const std::string& line, int step, int k, eta::sim::PhaseRadio::Counts& sent,
                       std::vector<eta::sim::PhaseRadio::Position>& exact) const {
    std::istringstream is(line);
    std::string word, pair;
    int s2 = 0, k2 = 0;
    if (!(is >> word >> s2 >> k2) || word != "GO" || s2 != step || k2 != k) {
      return "lockstep: expected 'GO " + std::to_string(step) + " " + std::to_string(k) + " ...', got '" + line + "'";
    }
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
      while (j < sc_.robots.size() && sc_.robots[j].id != id_of) ++j;
      if (j == sc_.robots.size()) return "lockstep: robot " + std::to_string(id_of) + " is not in the scenario";
      sent[static_cast<std::uint16_t>(id_of)] = static_cast<std::uint64_t>(n);
      exact.push_back(eta::sim::PhaseRadio::Position{static_cast<std::uint16_t>(id_of), px, py, sc_.robots[j].comm});
    }
    return "";
  }

  /// One period: sense, share, plan, the rounds, move, log. @return -1 to go on, else the exit code.
  int run_step(int step, std::ostream& log) {
    using namespace eta::sim;
    const SimOptions& opt = a_.flags.opt;
    const bool lockstep = a_.flags.lockstep;
    const std::uint64_t asserts_before = assert_count();
    NodeStep rec;
    rec.step = step;
    if (!lockstep) wait_until(sched_.period_start(step));
    rec.before = tr_.pos[self_];
    std::vector<bool> known(sc_.targets.size(), false);
    const std::string e = begin_robot_period(tr_, self_, step, static_cast<std::uint16_t>(step), planner_, known);
    if (!e.empty()) return fail(e, 1);
    for (std::size_t k = 0; k < known.size(); ++k) {
      if (known[k]) rec.sensed.push_back(static_cast<int>(k));
    }
    phases_.begin_period(static_cast<std::uint16_t>(step), rec.before.x, rec.before.y, sc_.robots[self_].comm);
    // A phase that is not Ok goes to this node's log on stderr (the period goes on).
    auto phase = [&](const char* what, eta::Status st) {
      if (st != eta::Status::Ok) std::cerr << "eta_node " << me_ << ": step " << step << " " << what << ": " << eta::to_string(st) << "\n";
    };
    phase("share", planner_.share());
    if (!lockstep && monotonic_us() > sched_.boundary(step, 0)) ++rec.deadline_misses;
    const std::uint32_t solves0 = planner_.telemetry().solves, failed0 = solves_without_answer(planner_.telemetry());
    for (int k = 0; k <= opt.rounds; ++k) {
      const std::string le = close_phase(step, k);
      if (!le.empty()) return fail(le, 1);
      (void)planner_.receive();
      const std::uint64_t t0 = monotonic_us();
      phase(k == 0 ? "plan" : "update", k == 0 ? planner_.plan() : planner_.update());
      rec.plan_us += static_cast<double>(monotonic_us() - t0);
      if (k < opt.rounds) phase("exchange", planner_.exchange());
      if (!lockstep && monotonic_us() > sched_.due(step, k)) ++rec.deadline_misses;
    }
    rec.unsolved = static_cast<int>(solves_without_answer(planner_.telemetry()) - failed0);
    rec.last_status = planner_.telemetry().solves != solves0 ? eta::milp::to_string(planner_.info().status) : "-";
    const Point2d plan = to_double(planner_.next_position());
    rec.blocked = !tr_.move(self_, plan);
    if (tr_.paths_overfull) return fail("ground truth: more obstacles within the robot's reach than the path search holds", 1);
    rec.violations = tr_.violations(self_, rec.before);
    tr_.mark_explored(self_);
    rec.after = tr_.pos[self_];
    for (std::uint8_t c : planner_.claims()) rec.claims.push_back(c);
    rec.frames_in = static_cast<std::uint32_t>(phases_.stats().delivered - delivered_);
    delivered_ = phases_.stats().delivered;
    // Stopped (run_guard.hpp): the log keeps the finished steps (a step an assert fired in is
    // not logged); the launcher sees the exit status.
    const StopReason stop = stop_requested();
    if (stop == StopReason::None || assert_count() == asserts_before) log << format_node_step(rec) << std::flush;
    if (stop != StopReason::None) {
      return fail("robot " + std::to_string(me_) + " stopped in step " + std::to_string(step) + " (" +
                      (stop == StopReason::Assert ? "assert: " + first_assert() : std::string(to_string(stop))) +
                      "); its log holds the finished steps",
                  kExitStopped);
    }
    return -1;
  }

  /// The run's totals for the log's footer.
  eta::sim::NodeLog totals() const {
    eta::sim::NodeLog totals;
    const auto& t = planner_.telemetry();
    totals.frames_sent = t.frames_sent;
    totals.bytes_sent = t.bytes_sent;
    for (std::size_t d = 0; d < static_cast<std::size_t>(eta::wire::Drop::kCount); ++d) totals.dropped[d] = t.dropped[d];
    totals.max_frame = phases_.stats().max_sent;
    totals.out_of_range = phases_.stats().out_of_range;
    totals.no_state = phases_.stats().no_state;
    totals.port_errors = phases_.stats().port_errors;
    totals.overflow = phases_.stats().overflow;
    return totals;
  }

  /// The planner's memory: the shared solver storage and this robot's explored grid, laid out
  /// as the simulator gives its robots theirs (eta::sim::grid_cells).
  static eta::planner::PlannerMemory memory(eta::sim::RobotMemory& m, eta::model::ExploredGrid<eta::Scalar, eta::sim::kSimGrid>& g,
                                            const eta::planner::PlannerSettings& ps) {
    eta::planner::PlannerMemory v = m.view();
    v.grid = g.view();
    v.grid.n = eta::sim::grid_cells(ps);
    return v;
  }

  const NodeArgs& a_;
  const eta::sim::Scenario& sc_;
  std::size_t self_;
  std::uint16_t me_;
  eta::sim::Truth tr_;
  std::unique_ptr<eta::sim::RobotMemory> mem_;
  std::unique_ptr<eta::model::ExploredGrid<eta::Scalar, eta::sim::kSimGrid>> grid_;
  eta::planner::PlannerCore planner_;
  eta::sim::PhaseRadio phases_;
  eta::sim::Schedule sched_;
  std::uint64_t delivered_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace eta::sim;
  install_run_guard("eta_node", false);  // SIGTERM ends a node at once (its log is written per step)
  NodeArgs a;
  const int parsed = parse_node_args(argc, argv, a);
  if (parsed >= 0) return parsed;
  Scenario sc;
  const std::string err = load_scenario_arg(a.flags.scenario, sc);
  if (!err.empty()) return fail("scenario " + err);
  std::size_t self = 0;
  while (self < sc.robots.size() && sc.robots[self].id != a.id) ++self;
  if (self == sc.robots.size()) return fail("robot " + std::to_string(a.id) + " is not in the scenario");
  if (a.flags.udp_base + static_cast<long>(sc.robots.size()) > 65535) return fail("--udp-base leaves no room for the team's ports");
  if (a.log_file.empty()) a.log_file = "node" + std::to_string(a.id) + ".log";
  NodePort port;
  int code = 0;
  const std::string pe = port.open(a, sc, self, &code);
  if (!pe.empty()) return fail(pe, code);
  if (a.start_us < 0) {
    std::cout << "READY " << a.id << std::endl;
    std::string word;
    long long t = -1;
    if (!(std::cin >> word >> t) || word != "START" || t < 0) return fail("expected 'START T' on stdin", 1);
    std::getline(std::cin, word);  // the rest of the START line: lock step reads lines after it
    a.start_us = t;
  }
  std::ofstream log(a.log_file);
  if (!log) return fail("cannot write " + a.log_file, 1);
  NodeRun run(a, sc, self, port.radio());
  return run.run(log);
}
