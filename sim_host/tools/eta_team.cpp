// eta_team: runs a team as one eta_node process per robot over a real port on this machine,
// collects each node's log, stops every process it started, and prints eta_sim's tables.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "eta/sim/child_process.hpp"
#include "eta/sim/fil.hpp"
#include "eta/sim/report.hpp"
#include "eta/sim/run_guard.hpp"
#include "eta/sim/simulator.hpp"
#include "eta/sim/team.hpp"
#include "tool_support.hpp"

namespace {

using eta::sim::tools::monotonic_us;
using eta::sim::tools::make_dir;


volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
/// SIGINT and SIGTERM set g_stop (the team is stopped and reaped); SIGPIPE is ignored.
void handle_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}


std::string self_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  std::string s(buf);
  return s.substr(0, s.rfind('/'));
}

/// One eta_node process and what the launcher knows of it.
struct Node {
  std::uint16_t id = 0;
  eta::sim::ChildProcess proc;
  std::string out_text;  ///< what it printed on stdout, not yet read as lines
  bool ready = false;
  // Lock step: the phase the node last said it is done with, and its frames sent by then.
  int done_step = 0, done_phase = -1;
  std::uint64_t sent = 0;
  std::string where;  ///< its true position this period ("X Y", exact)
};

/// Reads what node n has printed into n.out_text. @return false once its stdout is closed.
bool read_output(Node& n) {
  if (n.proc.out_fd() < 0) return false;
  pollfd p{n.proc.out_fd(), POLLIN, 0};
  if (poll(&p, 1, 0) <= 0 || (p.revents & (POLLIN | POLLHUP)) == 0) return true;
  char buf[512];
  const ssize_t k = read(n.proc.out_fd(), buf, sizeof buf);
  if (k <= 0) {
    n.proc.close_out();
    return false;
  }
  n.out_text.append(buf, static_cast<std::size_t>(k));
  return true;
}

/// Lock step: reads what the nodes printed; once every node is done with (step, k), tells every
/// node "GO step k ID:SENT ..." (each robot's frames sent so far). @return empty, else the error.
std::string lockstep_turn(std::vector<Node>& nodes, int& step, int& k, int rounds) {
  for (Node& n : nodes) {
    if (!read_output(n)) continue;
    std::size_t eol;
    while ((eol = n.out_text.find('\n')) != std::string::npos) {
      std::istringstream is(n.out_text.substr(0, eol));
      n.out_text.erase(0, eol + 1);
      std::string word;
      int s = 0, ph = 0;
      unsigned long long sent = 0;
      std::string x, y;
      if (!(is >> word) || word == "READY") continue;
      if (word != "DONE" || !(is >> s >> ph >> sent >> x >> y)) return "node " + std::to_string(n.id) + ": unexpected line on its stdout";
      n.done_step = s;
      n.done_phase = ph;
      n.sent = sent;
      n.where = x + " " + y;
    }
  }
  for (const Node& n : nodes) {
    if (n.done_step != step || n.done_phase != k) return "";  // someone is still working
  }
  std::string line = "GO " + std::to_string(step) + " " + std::to_string(k);
  for (const Node& n : nodes) line += " " + std::to_string(n.id) + ":" + std::to_string(n.sent) + " " + n.where;
  line += "\n";
  for (Node& n : nodes) {
    if (n.proc.in_fd() >= 0 && write(n.proc.in_fd(), line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
      return "cannot write to node " + std::to_string(n.id);
    }
  }
  if (++k > rounds) {
    k = 0;
    ++step;
  }
  return "";
}

/// How many nodes still run (reaping those that exited).
std::size_t running(std::vector<Node>& nodes) {
  std::size_t n = 0;
  for (Node& x : nodes) n += x.proc.running() ? 1u : 0u;
  return n;
}

/// A node team over a real port: one eta_node per robot, their logs in `logs`.
class NodeTeam {
 public:
  NodeTeam(const eta::sim::Scenario& sc, const eta::sim::tools::TeamFlags& flags, std::string node, std::string logs,
           long timeout_s)
      : sc_(sc), flags_(flags), node_(std::move(node)), logs_(std::move(logs)), timeout_s_(timeout_s), nodes_(sc.robots.size()) {}

  /// Starts every node, waits for them all to be ready, releases period 1 and runs until every
  /// node has exited (or the deadline, or a failure), then stops what still runs.
  /// @return empty, else the failure.
  std::string run() {
    std::string failure = start();
    if (failure.empty()) failure = wait_ready();
    if (failure.empty()) failure = release();
    if (failure.empty()) failure = flags_.lockstep ? run_lockstep() : run_real_time();
    std::vector<eta::sim::ChildProcess*> procs;
    for (Node& n : nodes_) procs.push_back(&n.proc);
    const int killed = eta::sim::ChildProcess::terminate_all(procs);
    int clean = 0;
    for (const Node& n : nodes_) clean += n.proc.succeeded() ? 1 : 0;
    std::cerr << "eta_team: " << nodes_.size() << " node processes over " << flags_.port << ": " << clean
              << " exited cleanly, " << killed << " stopped by eta_team; logs in " << logs_ << "\n";
    if (!failure.empty()) return failure;
    for (const Node& n : nodes_) {
      if (!n.proc.succeeded()) return "node " + std::to_string(n.id) + " failed (see " + err_file(n) + ")";
    }
    return "";
  }
  const std::vector<Node>& nodes() const { return nodes_; }
  std::string log_file(const Node& n) const { return logs_ + "/node" + std::to_string(n.id) + ".log"; }

 private:
  std::string err_file(const Node& n) const { return logs_ + "/node" + std::to_string(n.id) + ".err"; }

  std::string start() {
    for (std::size_t j = 0; j < nodes_.size(); ++j) {
      Node& n = nodes_[j];
      n.id = sc_.robots[j].id;
      std::vector<std::string> argv = {node_};
      for (const std::string& a : flags_.args()) argv.push_back(a);
      for (const std::string& a : {std::string("--id"), std::to_string(n.id), std::string("--log"), log_file(n)}) argv.push_back(a);
      (void)std::remove(log_file(n).c_str());
      eta::sim::SpawnOptions o;
      o.in = o.out = eta::sim::Stdio::Pipe;
      o.err = eta::sim::Stdio::File;
      o.err_file = err_file(n);
      const std::string e = n.proc.spawn(argv, o);
      if (!e.empty()) return e;
    }
    return "";
  }

  /// Until every node says READY (its port is up; DDS: every peer matched), at most 60 s.
  std::string wait_ready() {
    launched_ = monotonic_us();
    const std::uint64_t ready_by = launched_ + 60000000u;
    std::size_t ready = 0;
    while (ready < nodes_.size()) {
      if (g_stop) return "interrupted";
      if (monotonic_us() > ready_by) return "nodes not ready after 60 s";
      std::vector<pollfd> fds;
      std::vector<Node*> who;
      for (Node& n : nodes_) {
        if (!n.ready && n.proc.out_fd() >= 0) {
          fds.push_back(pollfd{n.proc.out_fd(), POLLIN, 0});
          who.push_back(&n);
        }
      }
      if (poll(fds.data(), fds.size(), 50) < 0 && errno != EINTR) return "poll failed";
      for (std::size_t k = 0; k < fds.size(); ++k) {
        if ((fds[k].revents & (POLLIN | POLLHUP)) == 0) continue;
        char buf[256];
        const ssize_t got = read(fds[k].fd, buf, sizeof buf);
        if (got <= 0) return "node " + std::to_string(who[k]->id) + " exited before it was ready (see " + err_file(*who[k]) + ")";
        who[k]->out_text.append(buf, static_cast<std::size_t>(got));
        if (who[k]->out_text.find("READY") != std::string::npos) {
          who[k]->ready = true;
          ++ready;
        }
      }
    }
    return "";
  }

  /// Period 1 starts a little later on the shared CLOCK_MONOTONIC (DDS: a settle time after the
  /// last match, so the first best-effort samples are not lost).
  std::string release() {
    std::cerr << "eta_team: all " << nodes_.size() << " nodes ready " << (monotonic_us() - launched_) / 1000 << " ms after launch\n";
    start_us_ = monotonic_us() + (flags_.port == "dds" ? 300000u : 100000u);
    const std::string line = "START " + std::to_string(start_us_) + "\n";
    for (Node& n : nodes_) {
      if (write(n.proc.in_fd(), line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
        return "cannot start node " + std::to_string(n.id);
      }
      n.out_text.clear();
      if (!flags_.lockstep) n.proc.close_in();  // lock step: the launcher keeps talking to the nodes
    }
    return "";
  }

  /// Real time: until every node has exited, or --timeout-s after the last period.
  std::string run_real_time() {
    const eta::sim::SimOptions& opt = flags_.opt;
    const std::uint64_t end_by = start_us_ +
                                 static_cast<std::uint64_t>(opt.steps) * static_cast<std::uint64_t>(flags_.period_ms) * 1000u +
                                 static_cast<std::uint64_t>(timeout_s_) * 1000000u;
    while (running(nodes_) > 0) {
      if (g_stop) return "interrupted";
      if (monotonic_us() > end_by) return "nodes still running " + std::to_string(timeout_s_) + " s after the last period";
      usleep(20000);
    }
    return "";
  }

  /// Lock step: no deadline from the clock; a node that stops answering ends the run after --timeout-s.
  std::string run_lockstep() {
    const eta::sim::SimOptions& opt = flags_.opt;
    int step = 1, phase = 0;
    std::uint64_t last_turn = monotonic_us();
    while (running(nodes_) > 0) {
      if (g_stop) return "interrupted";
      const int before = step * 1000 + phase;
      const std::string e = lockstep_turn(nodes_, step, phase, opt.rounds);
      if (!e.empty()) return e;
      if (step * 1000 + phase != before) last_turn = monotonic_us();
      if (monotonic_us() > last_turn + static_cast<std::uint64_t>(timeout_s_) * 1000000u) {
        std::string waiting;
        for (const Node& n : nodes_) {
          if (!n.proc.exited() && (n.done_step != step || n.done_phase != phase)) waiting += " " + std::to_string(n.id);
        }
        return "lock step: step " + std::to_string(step) + " phase " + std::to_string(phase) + ": no word from node(s)" + waiting +
               " for " + std::to_string(timeout_s_) + " s";
      }
      for (const Node& n : nodes_) {
        if (n.proc.exited() && !n.proc.succeeded() && step <= opt.steps) {
          return "node " + std::to_string(n.id) + " failed in step " + std::to_string(step) + " (see " + err_file(n) + ")";
        }
      }
      usleep(1000);
    }
    return "";
  }

  const eta::sim::Scenario& sc_;
  const eta::sim::tools::TeamFlags& flags_;
  std::string node_, logs_;
  long timeout_s_;
  std::vector<Node> nodes_;
  std::uint64_t launched_ = 0, start_us_ = 0;
};

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// What to produce besides the tables.
struct Outputs {
  bool check_sim = false;
  std::string json_file, svg_dir;
};

/// Prints the team's result as eta_sim's tables (title first, `extra` after them), compares it
/// with eta_sim's in-process run under --check-sim (`mode`: how the phases were released;
/// `misses`: real-time deadline misses, which make a difference "not compared"), writes the
/// JSON and SVGs. @return the exit code (0, 1 different or failed, 3 violations, 4 not compared).
int report_team(const eta::sim::Scenario& sc, const eta::sim::tools::TeamFlags& flags, const eta::sim::MethodResult& team,
                const std::string& title, const std::string& extra, const std::string& mode, int misses, const Outputs& outs) {
  using namespace eta::sim;
  const SimOptions& opt = flags.opt;
  const Method method = flags.method_id;
  RunReport report;
  report.scenario = &sc;
  report.options = opt;
  report.loss_spec = flags.port;
  report.trace_hash = team.trace_hash;
  report.methods.push_back(team);
  std::cout << title << "\n";
  print_tables(report, std::cout);
  (void)print_warnings(report, "eta_team", std::cerr);
  std::cout << extra;
  int rc = 0;
  if (outs.check_sim) {
    MethodResult sim;
    const std::string se = run_method(sc, method, opt, sim);
    if (!se.empty()) {
      std::cerr << "eta_team: eta_sim: " << se << "\n";
      return 1;
    }
    if (sim.partial) {
      std::cerr << "eta_team: the reference simulation stopped early (" << sim.stop_reason << ")\n";
      return eta::sim::kExitStopped;
    }
    const std::string diff = compare_allocation(sc, team, sim);
    const std::size_t positions = team.steps.size() * sc.robots.size();
    std::string loss;
    for (const std::string& l : flags.loss) loss += (loss.empty() ? "" : "+") + l;
    const std::string what = "Allocation vs eta_sim (" + (loss.empty() ? std::string("no loss") : "loss " + loss + ", seed " +
                             std::to_string(opt.seed)) + ", " + mode + "): ";
    if (diff.empty()) {
      std::cout << what << "identical (" << positions << " positions bit for bit, covered/known in all " << team.steps.size()
                << " steps)\n";
    } else if (misses > 0) {
      // Real time on a machine too busy for it: frames reached the wrong phase. That is the
      // deadline outcome, not an allocation verdict (--lockstep compares under any load).
      std::cout << what << "not compared: " << misses << " period deadline misses (the machine was too busy for "
                << flags.period_ms << " ms periods; --lockstep compares whatever the load)\n";
      rc = 4;
    } else {
      std::cout << what << "DIFFERENT\n" << diff;
      rc = 1;
    }
  }
  if (!outs.json_file.empty()) {
    std::ofstream f(outs.json_file);
    if (!f) {
      std::cerr << "eta_team: cannot write " << outs.json_file << "\n";
      return 1;
    }
    write_json(report, f);
  }
  if (!outs.svg_dir.empty()) {
    const std::string we = !tools::make_dir(outs.svg_dir) ? "cannot create directory " + outs.svg_dir : write_svgs(report, outs.svg_dir);
    if (!we.empty()) {
      std::cerr << "eta_team: " << we << "\n";
      return 1;
    }
  }
  if (team.violations != 0) rc = 3;
  return rc;
}

/// Median and max of v (0, 0 when empty).
std::pair<std::uint64_t, std::uint64_t> median_max(std::vector<std::uint64_t> v) {
  if (v.empty()) return {0, 0};
  std::sort(v.begin(), v.end());
  return {v[(v.size() - 1) / 2], v.back()};
}

/// --port m4: the firmware-in-the-loop team (eta/sim/fil.hpp). @return the exit code.
int run_m4_team(const eta::sim::Scenario& sc, const eta::sim::tools::TeamFlags& flags, eta::sim::FilOptions fil, const Outputs& outs) {
  using namespace eta::sim;
  handle_stop_signals();
  fil.stop = &g_stop;
  MethodResult team;
  FilReport rep;
  const std::string e = run_fil(sc, flags.method_id, flags.opt, fil, team, rep);
  std::cerr << "eta_team: " << rep.qemu_started << " QEMU processes started, " << rep.qemu_left << " left running; logs in "
            << fil.log_dir << "\n";
  if (!e.empty()) {
    std::cerr << "eta_team: " << e << "\n";
    return 1;
  }
  std::ostringstream title, extra;
  title << "eta_team: " << rep.robots.size() << " firmware images (" << fil.image << ", qemu " << fil.machine
        << " -icount shift=0) on an emulated serial radio, " << flags.opt.steps << " periods, " << flags.opt.rounds
        << " round(s), lock step\n";
  extra << "\nOnboard (instructions under -icount shift=0; stack: painted, high-water mark)\n";
  extra << "robot  plan/update calls  instr/call median  instr/call max  instr/period median  instr/period max  stack used/of [B]\n";
  std::vector<std::uint64_t> all_calls, all_periods;
  std::uint32_t stack_max = 0;
  for (const FilRobotReport& r : rep.robots) {
    const auto c = median_max(r.call_instructions), p = median_max(r.period_instructions);
    all_calls.insert(all_calls.end(), r.call_instructions.begin(), r.call_instructions.end());
    all_periods.insert(all_periods.end(), r.period_instructions.begin(), r.period_instructions.end());
    stack_max = std::max(stack_max, r.stack_used);
    char line[200];
    std::snprintf(line, sizeof line, "%5u  %17zu  %17llu  %14llu  %19llu  %16llu  %u/%u\n", r.id, r.call_instructions.size(),
                  static_cast<unsigned long long>(c.first), static_cast<unsigned long long>(c.second),
                  static_cast<unsigned long long>(p.first), static_cast<unsigned long long>(p.second), r.stack_used, r.stack_bytes);
    extra << line;
  }
  const auto c = median_max(all_calls), p = median_max(all_periods);
  extra << "team: instructions per planning call median " << c.first << ", max " << c.second << "; per period median " << p.first
        << ", max " << p.second << "; stack high-water max " << stack_max << " B\n";
  if (!rep.robots.empty()) {
    const FilRobotReport& r = rep.robots.front();
    extra << "image: text " << r.text << " B, data " << r.data << " B, bss " << r.bss << " B (flash 1,048,576, SRAM 131,072: "
          << (r.data + r.bss + r.stack_bytes) << " B used with the " << r.stack_bytes << " B stack region); sizeof(Planner) "
          << r.planner_bytes << " B\n";
  }
  std::uint32_t malformed = 0, dropped = 0;
  for (const FilRobotReport& r : rep.robots) {
    malformed += r.link.malformed();
    dropped += r.link.frames_dropped + r.link.tx_full;
  }
  extra << "serial lines: malformed packets at the images " << malformed << ", frames dropped or refused by full queues " << dropped
        << "; wall time " << static_cast<long long>(rep.wall_s * 1000) << " ms\n";
  return report_team(sc, flags, team, title.str(), extra.str(), "firmware in the loop, lock step", 0, outs);
}

/// The node team's logs read back and scored as eta_sim's tables. @return the exit code.
int report_node_team(const eta::sim::Scenario& sc, const eta::sim::tools::TeamFlags& flags, const NodeTeam& team,
                     const Outputs& outs) {
  using namespace eta::sim;
  const SimOptions& opt = flags.opt;
  const std::vector<Node>& nodes = team.nodes();
  std::vector<NodeLog> node_logs(nodes.size());
  int misses = 0;
  std::uint64_t gated = 0, no_state = 0, port_errors = 0, overflow = 0;
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    const std::string path = team.log_file(nodes[j]);
    const std::string e = parse_node_log(read_file(path), node_logs[j]);
    if (!e.empty() || !node_logs[j].complete) {
      std::cerr << "eta_team: " << path << ": " << (e.empty() ? "incomplete" : e) << "\n";
      return 1;
    }
    for (const auto& st : node_logs[j].steps) misses += st.deadline_misses;
    gated += node_logs[j].out_of_range;
    no_state += node_logs[j].no_state;
    port_errors += node_logs[j].port_errors;
    overflow += node_logs[j].overflow;
  }
  MethodResult result;
  const std::string e = assemble_team(sc, flags.method_id, opt, node_logs, result);
  if (!e.empty()) {
    std::cerr << "eta_team: " << e << "\n";
    return 1;
  }
  std::ostringstream title, network;
  title << "eta_team: " << nodes.size() << " processes over " << flags.port << ", " << opt.steps << " periods of "
        << flags.period_ms << " ms, " << opt.rounds << " round(s)\n";
  network << "Network: frames out of radio range (range gate) " << gated << ", senders without a State " << no_state
          << ", port errors " << port_errors << ", frames dropped by full phase buffers " << overflow
          << "; period deadline misses " << misses << "\n";
  return report_team(sc, flags, result, title.str(), network.str(), flags.lockstep ? "lock step" : "real time", misses, outs);
}

/// DDS: CYCLONEDDS_URI, from --dds-config or this tree's loopback-only configuration when unset.
/// @return empty, else the error.
std::string configure_dds(const std::string& dds_config) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    const std::string cfg = dds_config.empty() ? std::string(ETA_CYCLONEDDS_CONFIG) : dds_config;
    char abs[PATH_MAX];
    if (realpath(cfg.c_str(), abs) == nullptr) return "no Cyclone DDS config at " + cfg;
    setenv("CYCLONEDDS_URI", (std::string("file://") + abs).c_str(), 1);
  }
  std::cerr << "eta_team: CYCLONEDDS_URI=" << std::getenv("CYCLONEDDS_URI") << "\n";
  return "";
}


}  // namespace

int main(int argc, char** argv) {
  eta::sim::install_run_guard("eta_team", false);  // its own SIGINT / SIGTERM handling follows
  using namespace eta::sim;
  std::string logs = "eta_team_logs", json_file, node, dds_config, svg_dir, m4_build;
  long timeout_s = -1, watchdog = 1000;
  bool check_sim = false;
  FilOptions fil;
  tools::TeamFlags flags;
  cli::CommandLine cl("eta_team", "eta_team: runs a team as one process per robot on this machine; the team flags go to every node");
  cl.text("--logs", &logs, "where each node's log and stderr go (default: eta_team_logs)", "--logs needs a directory", "DIR");
  cl.text("--json", &json_file, "the results as JSON (eta_sim's format)", "--json needs a file", "FILE");
  cl.text("--svg", &svg_dir, "one SVG per step and DIR/index.html, the run viewer (as eta_sim's)", "--svg needs a directory", "DIR");
  cl.flag("--check-sim", &check_sim,
          "also run eta_sim's simulation in process (no loss) and require the same allocation: every position bit for "
          "bit, covered/known per step");
  cl.text("--dds-config", &dds_config,
          "DDS: Cyclone DDS config when CYCLONEDDS_URI is unset (default: the loopback-only port/cyclonedds/loopback.xml "
          "of this source tree)",
          "--dds-config needs a file", "FILE");
  cl.text("--node", &node, "the eta_node binary (default: next to eta_team)", "--node needs a path", "PATH");
  cl.integer("--timeout-s", &timeout_s, 1, 86400,
             "stop everything after T s past the last period (default: 30; --port m4: the wall-clock bound on one image's "
             "answer, default 120)");
  cl.text("--m4-build", &m4_build,
          "firmware in the loop (--port m4): the stm32f405 preset's build tree (its bin/eta_fil_robot); each robot is that "
          "image in its own qemu-system-arm -M netduinoplus2 -icount shift=0, on a serial line to eta_team, which is the "
          "radio medium (eta_sim's: range, --loss, --seed) and the world, in lock step",
          "--m4-build needs a directory", "DIR");
  cl.repeated("--fil-inject", "make robot ID misbehave from period STEP: hardfault, hang, garbage", "--fil-inject needs KIND:ID@STEP",
              [&fil](const std::string& v) {
                FilOptions::Inject in;
                const std::string e = parse_fil_inject(v, in);
                if (e.empty()) fil.inject.push_back(in);
                return e;
              }, "K:ID@STEP");
  cl.integer("--fil-watchdog-minstr", &watchdog, 1, 4000000, "an image's budget per phase [million instructions] (default: 1000)");
  cl.text("--qemu", &fil.qemu, "qemu-system-arm (default: from PATH)", "--qemu needs a path", "PATH");
  tools::add_team_options(cl, flags);
  const int parsed = cl.parse(argc, argv);
  if (parsed >= 0) return parsed;
  const std::string inconsistent = tools::check_team_flags(flags);
  if (!inconsistent.empty()) return cl.error(inconsistent);
  Scenario sc;
  const std::string err = load_scenario_arg(flags.scenario, sc);
  if (!err.empty()) {
    std::cerr << "eta_team: scenario " << err << "\n";
    return 2;
  }
  if (sc.robots.empty()) return cl.error("the scenario has no robots");
  if (!make_dir(logs)) {
    std::cerr << "eta_team: cannot create directory " << logs << "\n";
    return 2;
  }
  const Outputs outs{check_sim, json_file, svg_dir};
  if (flags.port == "m4") {
    if (m4_build.empty()) return cl.error("--port m4 needs --m4-build DIR (the stm32f405 preset's build tree)");
    if (flags.lockstep || flags.period_ms != 1000) std::cerr << "eta_team: --port m4 is always lock step (--lockstep, --period-ms ignored)\n";
    fil.image = m4_build + "/bin/eta_fil_robot";
    fil.log_dir = logs;
    fil.timeout_s = timeout_s > 0 ? static_cast<double>(timeout_s) : 120.0;
    fil.watchdog_minstr = static_cast<std::uint32_t>(watchdog);
    return run_m4_team(sc, flags, fil, outs);
  }
  if (!fil.inject.empty() || !m4_build.empty()) return cl.error("--m4-build and --fil-inject need --port m4");
  if (timeout_s < 0) timeout_s = 30;
  if (node.empty()) node = self_dir() + "/eta_node";
  if (access(node.c_str(), X_OK) != 0) {
    std::cerr << "eta_team: no eta_node at " << node << " (use --node)\n";
    return 2;
  }
  if (flags.port == "dds") {
    const std::string e = configure_dds(dds_config);
    if (!e.empty()) {
      std::cerr << "eta_team: " << e << "\n";
      return 2;
    }
  }
  handle_stop_signals();
  NodeTeam team(sc, flags, node, logs, timeout_s);
  const std::string failure = team.run();
  if (!failure.empty()) {
    std::cerr << "eta_team: " << failure << "\n";
    return 1;
  }
  return report_node_team(sc, flags, team, outs);
}
