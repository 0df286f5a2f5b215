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

#include "eta/sim/fil.hpp"
#include "eta/sim/report.hpp"
#include "eta/sim/run_guard.hpp"
#include "eta/sim/simulator.hpp"
#include "eta/sim/team.hpp"
#include "tool_support.hpp"

namespace {

using eta::sim::tools::monotonic_us;
using eta::sim::tools::make_dir;

const char* kUsage =
    "usage: eta_team [options]: the team flags below go to every node\n"
    "  --logs DIR              where each node's log and stderr go (default: eta_team_logs)\n"
    "  --json FILE             the results as JSON (eta_sim's format)\n"
    "  --svg DIR               one SVG per step and DIR/index.html, the run viewer (as eta_sim's)\n"
    "  --check-sim             also run eta_sim's simulation in process (no loss) and require the\n"
    "                          same allocation: every position bit for bit, covered/known per step\n"
    "  --dds-config FILE       DDS: Cyclone DDS config when CYCLONEDDS_URI is unset (default: the\n"
    "                          loopback-only port/cyclonedds/loopback.xml of this source tree)\n"
    "  --node PATH             the eta_node binary (default: next to eta_team)\n"
    "  --timeout-s T           stop everything after T s past the last period (default: 30; --port m4:\n"
    "                          the wall-clock bound on one image's answer, default 120)\n"
    "  Firmware in the loop (--port m4): each robot is the eta_fil_robot image in its own\n"
    "  qemu-system-arm -M netduinoplus2 -icount shift=0, on a serial line to eta_team, which is the\n"
    "  radio medium (eta_sim's: range, --loss, --seed) and the world, in lock step.\n"
    "  --m4-build DIR          the stm32f405 preset's build tree (its bin/eta_fil_robot)\n"
    "  --fil-inject K:ID@STEP  make robot ID misbehave from period STEP: hardfault, hang, garbage\n"
    "  --fil-watchdog-minstr N an image's budget per phase [million instructions] (default: 1000)\n"
    "  --qemu PATH             qemu-system-arm (default: from PATH)\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage_error(const std::string& what) {
  std::cerr << "eta_team: " << what << " (see --help)\n";
  return 2;
}

std::string self_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  std::string s(buf);
  return s.substr(0, s.rfind('/'));
}

struct Child {
  std::uint16_t id = 0;
  pid_t pid = -1;
  int in = -1, out = -1;  ///< its stdin (we write), its stdout (we read)
  std::string out_text;
  bool ready = false, exited = false;
  int status = 0;
  // Lock step: the phase the node last said it is done with, and its frames sent by then.
  int done_step = 0, done_phase = -1;
  std::uint64_t sent = 0;
  std::string where;  ///< its true position this period ("X Y", exact)
};

/// Lock step: reads what the nodes printed; once every node is done with (step, k), tells every
/// node "GO step k ID:SENT ..." (each robot's frames sent so far). @return empty, else the error.
std::string lockstep_turn(std::vector<Child>& kids, int& step, int& k, int rounds) {
  for (Child& c : kids) {
    if (c.out < 0) continue;
    pollfd p{c.out, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0 || (p.revents & (POLLIN | POLLHUP)) == 0) continue;
    char buf[512];
    const ssize_t n = read(c.out, buf, sizeof buf);
    if (n <= 0) {
      close(c.out);
      c.out = -1;
      continue;
    }
    c.out_text.append(buf, static_cast<std::size_t>(n));
    std::size_t eol;
    while ((eol = c.out_text.find('\n')) != std::string::npos) {
      std::istringstream is(c.out_text.substr(0, eol));
      c.out_text.erase(0, eol + 1);
      std::string word;
      int s = 0, ph = 0;
      unsigned long long sent = 0;
      std::string x, y;
      if (!(is >> word) || word == "READY") continue;
      if (word != "DONE" || !(is >> s >> ph >> sent >> x >> y)) return "node " + std::to_string(c.id) + ": unexpected line on its stdout";
      c.done_step = s;
      c.done_phase = ph;
      c.sent = sent;
      c.where = x + " " + y;
    }
  }
  for (const Child& c : kids) {
    if (c.done_step != step || c.done_phase != k) return "";  // someone is still working
  }
  std::string line = "GO " + std::to_string(step) + " " + std::to_string(k);
  for (const Child& c : kids) line += " " + std::to_string(c.id) + ":" + std::to_string(c.sent) + " " + c.where;
  line += "\n";
  for (Child& c : kids) {
    if (c.in >= 0 && write(c.in, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
      return "cannot write to node " + std::to_string(c.id);
    }
  }
  if (++k > rounds) {
    k = 0;
    ++step;
  }
  return "";
}

/// Starts one node. @return empty, else the error.
std::string spawn(Child& c, const std::string& node, const std::vector<std::string>& args, const std::string& err_file) {
  int to_child[2], from_child[2];
  if (pipe2(to_child, O_CLOEXEC) != 0) return std::string("pipe: ") + std::strerror(errno);
  if (pipe2(from_child, O_CLOEXEC) != 0) {
    close(to_child[0]);
    close(to_child[1]);
    return std::string("pipe: ") + std::strerror(errno);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(node.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return std::string("fork: ") + std::strerror(errno);
  if (pid == 0) {
    const int err = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(to_child[0], 0);
    dup2(from_child[1], 1);
    if (err >= 0) dup2(err, 2);
    execv(node.c_str(), argv.data());
    _exit(127);
  }
  close(to_child[0]);
  close(from_child[1]);
  c.pid = pid;
  c.in = to_child[1];
  c.out = from_child[0];
  return "";
}

/// Reaps children that have exited. @return how many are still running.
std::size_t reap(std::vector<Child>& kids) {
  std::size_t running = 0;
  for (Child& c : kids) {
    if (c.pid <= 0 || c.exited) continue;
    int st = 0;
    const pid_t r = waitpid(c.pid, &st, WNOHANG);
    if (r == c.pid) {
      c.exited = true;
      c.status = st;
    } else {
      ++running;
    }
  }
  return running;
}

/// Stops every child still running: SIGTERM, then SIGKILL after 2 s. @return how many were killed.
int stop_all(std::vector<Child>& kids) {
  (void)reap(kids);
  int killed = 0;
  for (Child& c : kids) {
    if (c.pid > 0 && !c.exited) {
      kill(c.pid, SIGTERM);
      ++killed;
    }
  }
  const std::uint64_t until = monotonic_us() + 2000000u;
  while (reap(kids) > 0 && monotonic_us() < until) usleep(10000);
  for (Child& c : kids) {
    if (c.pid > 0 && !c.exited) kill(c.pid, SIGKILL);
  }
  for (Child& c : kids) {
    if (c.pid > 0 && !c.exited) {
      int st = 0;
      waitpid(c.pid, &st, 0);
      c.exited = true;
      c.status = st;
    }
    if (c.in >= 0) close(c.in);
    if (c.out >= 0) close(c.out);
    c.in = c.out = -1;
  }
  return killed;
}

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
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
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

}  // namespace

int main(int argc, char** argv) {
  eta::sim::install_run_guard("eta_team", false);  // its own SIGINT / SIGTERM handling follows
  using namespace eta::sim;
  std::string logs = "eta_team_logs", json_file, node, dds_config, svg_dir, m4_build;
  long timeout_s = -1, watchdog = 1000;
  bool check_sim = false;
  FilOptions fil;
  tools::TeamFlags flags;
  const std::string parsed = tools::parse_args(argc, argv, flags, kUsage, [&](const std::string& a, auto value) -> std::string {
    std::string v;
    if (a == "--dds-config") {
      if (!value(dds_config)) return "--dds-config needs a file";
    } else if (a == "--logs") {
      if (!value(logs)) return "--logs needs a directory";
    } else if (a == "--json") {
      if (!value(json_file)) return "--json needs a file";
    } else if (a == "--svg") {
      if (!value(svg_dir)) return "--svg needs a directory";
    } else if (a == "--check-sim") {
      check_sim = true;
    } else if (a == "--node") {
      if (!value(node)) return "--node needs a path";
    } else if (a == "--timeout-s") {
      if (!value(v) || !tools::to_long(v, 1, 86400, timeout_s)) return "--timeout-s needs an integer in [1, 86400]";
    } else if (a == "--m4-build") {
      if (!value(m4_build)) return "--m4-build needs a directory";
    } else if (a == "--fil-inject") {
      FilOptions::Inject in;
      if (!value(v)) return "--fil-inject needs KIND:ID@STEP";
      const std::string e = parse_fil_inject(v, in);
      if (!e.empty()) return e;
      fil.inject.push_back(in);
    } else if (a == "--fil-watchdog-minstr") {
      if (!value(v) || !tools::to_long(v, 1, 4000000, watchdog)) return "--fil-watchdog-minstr needs an integer in [1, 4000000]";
    } else if (a == "--qemu") {
      if (!value(fil.qemu)) return "--qemu needs a path";
    } else {
      return "unknown option '" + a + "'";
    }
    return "";
  });
  if (parsed == "help") return 0;
  if (!parsed.empty()) return usage_error(parsed);
  const SimOptions& opt = flags.opt;
  const std::string& port = flags.port;
  const long period_ms = flags.period_ms;
  const Method method = flags.method_id;
  Scenario sc;
  const std::string err = load_scenario_arg(flags.scenario, sc);
  if (!err.empty()) {
    std::cerr << "eta_team: scenario " << err << "\n";
    return 2;
  }
  if (sc.robots.empty()) return usage_error("the scenario has no robots");
  if (!make_dir(logs)) {
    std::cerr << "eta_team: cannot create directory " << logs << "\n";
    return 2;
  }
  Outputs outs{check_sim, json_file, svg_dir};
  if (port == "m4") {
    if (m4_build.empty()) return usage_error("--port m4 needs --m4-build DIR (the stm32f405 preset's build tree)");
    if (flags.lockstep || flags.period_ms != 1000) std::cerr << "eta_team: --port m4 is always lock step (--lockstep, --period-ms ignored)\n";
    fil.image = m4_build + "/bin/eta_fil_robot";
    fil.log_dir = logs;
    fil.timeout_s = timeout_s > 0 ? static_cast<double>(timeout_s) : 120.0;
    fil.watchdog_minstr = static_cast<std::uint32_t>(watchdog);
    return run_m4_team(sc, flags, fil, outs);
  }
  if (!fil.inject.empty() || !m4_build.empty()) return usage_error("--m4-build and --fil-inject need --port m4");
  if (timeout_s < 0) timeout_s = 30;
  if (node.empty()) node = self_dir() + "/eta_node";
  if (access(node.c_str(), X_OK) != 0) {
    std::cerr << "eta_team: no eta_node at " << node << " (use --node)\n";
    return 2;
  }
  if (port == "dds") {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    if (uri == nullptr || *uri == '\0') {
      std::string cfg = dds_config.empty() ? std::string(ETA_CYCLONEDDS_CONFIG) : dds_config;
      char abs[PATH_MAX];
      if (realpath(cfg.c_str(), abs) == nullptr) {
        std::cerr << "eta_team: no Cyclone DDS config at " << cfg << "\n";
        return 2;
      }
      setenv("CYCLONEDDS_URI", (std::string("file://") + abs).c_str(), 1);
    }
    std::cerr << "eta_team: CYCLONEDDS_URI=" << std::getenv("CYCLONEDDS_URI") << "\n";
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  // Start every node.
  std::vector<Child> kids(sc.robots.size());
  std::string failure;
  for (std::size_t j = 0; j < sc.robots.size() && failure.empty(); ++j) {
    Child& c = kids[j];
    c.id = sc.robots[j].id;
    const std::string base = logs + "/node" + std::to_string(c.id);
    std::vector<std::string> args = flags.args();
    for (const std::string& x : {std::string("--id"), std::to_string(c.id), std::string("--log"), base + ".log"}) args.push_back(x);
    (void)std::remove((base + ".log").c_str());
    failure = spawn(c, node, args, base + ".err");
  }
  // Wait until every node says READY (its port is up; DDS: every peer matched).
  const std::uint64_t launched = monotonic_us();
  const std::uint64_t ready_by = launched + 60000000u;
  std::size_t ready = 0;
  while (failure.empty() && ready < kids.size()) {
    if (g_stop) failure = "interrupted";
    if (monotonic_us() > ready_by) failure = "nodes not ready after 60 s";
    std::vector<pollfd> fds;
    std::vector<Child*> who;
    for (Child& c : kids) {
      if (!c.ready && c.out >= 0) {
        fds.push_back(pollfd{c.out, POLLIN, 0});
        who.push_back(&c);
      }
    }
    if (poll(fds.data(), fds.size(), 50) < 0 && errno != EINTR) failure = "poll failed";
    for (std::size_t k = 0; k < fds.size() && failure.empty(); ++k) {
      if ((fds[k].revents & (POLLIN | POLLHUP)) == 0) continue;
      char buf[256];
      const ssize_t n = read(fds[k].fd, buf, sizeof buf);
      if (n <= 0) {
        failure = "node " + std::to_string(who[k]->id) + " exited before it was ready (see " + logs + "/node" +
                  std::to_string(who[k]->id) + ".err)";
        break;
      }
      who[k]->out_text.append(buf, static_cast<std::size_t>(n));
      if (who[k]->out_text.find("READY") != std::string::npos) {
        who[k]->ready = true;
        ++ready;
      }
    }
  }
  std::uint64_t start = 0;
  if (failure.empty()) {
    // Period 1 starts a little later on the shared CLOCK_MONOTONIC (DDS: a settle time after
    // the last match, so the first best-effort samples are not lost).
    std::cerr << "eta_team: all " << kids.size() << " nodes ready " << (monotonic_us() - launched) / 1000 << " ms after launch\n";
    start = monotonic_us() + (port == "dds" ? 300000u : 100000u);
    const std::string line = "START " + std::to_string(start) + "\n";
    for (Child& c : kids) {
      if (write(c.in, line.data(), line.size()) != static_cast<ssize_t>(line.size())) failure = "cannot start node " + std::to_string(c.id);
      c.out_text.clear();
      if (!flags.lockstep) {  // lock step: the launcher keeps talking to the nodes
        close(c.in);
        c.in = -1;
      }
    }
  }
  // Run: until every node has exited, or the deadline.
  const std::uint64_t end_by = start + static_cast<std::uint64_t>(opt.steps) * static_cast<std::uint64_t>(period_ms) * 1000u +
                               static_cast<std::uint64_t>(timeout_s) * 1000000u;
  // Lock step: no deadline from the clock; a node that stops answering ends the run after --timeout-s.
  int lock_step = 1, lock_phase = 0;
  std::uint64_t last_turn = monotonic_us();
  while (failure.empty() && reap(kids) > 0) {
    if (g_stop) failure = "interrupted";
    if (flags.lockstep) {
      const int before = lock_step * 1000 + lock_phase;
      failure = lockstep_turn(kids, lock_step, lock_phase, opt.rounds);
      if (lock_step * 1000 + lock_phase != before) last_turn = monotonic_us();
      if (failure.empty() && monotonic_us() > last_turn + static_cast<std::uint64_t>(timeout_s) * 1000000u) {
        std::string waiting;
        for (const Child& c : kids) {
          if (!c.exited && (c.done_step != lock_step || c.done_phase != lock_phase)) waiting += " " + std::to_string(c.id);
        }
        failure = "lock step: step " + std::to_string(lock_step) + " phase " + std::to_string(lock_phase) + ": no word from node(s)" +
                  waiting + " for " + std::to_string(timeout_s) + " s";
      }
      for (const Child& c : kids) {
        if (failure.empty() && c.exited && !(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0) && lock_step <= opt.steps) {
          failure = "node " + std::to_string(c.id) + " failed in step " + std::to_string(lock_step) + " (see " + logs + "/node" +
                    std::to_string(c.id) + ".err)";
        }
      }
      usleep(1000);
      continue;
    }
    if (monotonic_us() > end_by) failure = "nodes still running " + std::to_string(timeout_s) + " s after the last period";
    usleep(20000);
  }
  const int killed = stop_all(kids);
  int clean = 0;
  for (const Child& c : kids) clean += c.exited && WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0 ? 1 : 0;
  std::cerr << "eta_team: " << kids.size() << " node processes over " << port << ": " << clean << " exited cleanly, " << killed
            << " stopped by eta_team; logs in " << logs << "\n";
  if (!failure.empty()) {
    std::cerr << "eta_team: " << failure << "\n";
    return 1;
  }
  for (const Child& c : kids) {
    if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
      std::cerr << "eta_team: node " << c.id << " failed (see " << logs << "/node" << c.id << ".err)\n";
      return 1;
    }
  }

  // Collect and score.
  std::vector<NodeLog> node_logs(kids.size());
  int misses = 0;
  std::uint64_t gated = 0, no_state = 0, port_errors = 0, overflow = 0;
  for (std::size_t j = 0; j < kids.size(); ++j) {
    const std::string path = logs + "/node" + std::to_string(kids[j].id) + ".log";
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
  MethodResult team;
  const std::string e = assemble_team(sc, method, opt, node_logs, team);
  if (!e.empty()) {
    std::cerr << "eta_team: " << e << "\n";
    return 1;
  }
  std::ostringstream title, network;
  title << "eta_team: " << kids.size() << " processes over " << port << ", " << opt.steps << " periods of " << period_ms
        << " ms, " << opt.rounds << " round(s)\n";
  network << "Network: frames out of radio range (range gate) " << gated << ", senders without a State " << no_state
          << ", port errors " << port_errors << ", frames dropped by full phase buffers " << overflow
          << "; period deadline misses " << misses << "\n";
  return report_team(sc, flags, team, title.str(), network.str(), flags.lockstep ? "lock step" : "real time", misses, outs);
}
