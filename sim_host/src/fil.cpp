#include "eta/sim/fil.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

#include "eta/sim/child_process.hpp"
#include "eta/sim/simulator.hpp"

namespace eta::sim {
namespace {

namespace sitl = port::sitl;
using port::SerialLink;

double wall_s() {
  using namespace std::chrono;
  return duration_cast<duration<double>>(steady_clock::now().time_since_epoch()).count();
}

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

/// The host end of an image's serial line: a connected Unix socket, non-blocking.
struct SocketStream {
  int fd = -1;
  bool eof = false;
  static std::size_t write(void* ctx, const std::uint8_t* b, std::size_t len) {
    auto* s = static_cast<SocketStream*>(ctx);
    const ssize_t n = ::send(s->fd, b, len, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) s->eof = true;
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  static std::size_t read(void* ctx, std::uint8_t* b, std::size_t cap) {
    auto* s = static_cast<SocketStream*>(ctx);
    const ssize_t n = ::recv(s->fd, b, cap, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) s->eof = true;
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
};

/// One robot's image: its QEMU process, its line, its report.
struct Image {
  std::uint16_t id = 0;
  ChildProcess qemu;
  int listen_fd = -1;
  SocketStream stream;
  std::unique_ptr<SerialLink> link;
  std::string socket_path, log_path;
  port::Radio medium{nullptr, nullptr};  ///< its port on the simulated medium (set by init)
  FilRobotReport report;
};


/// Every image of the run. The destructor stops whatever still runs.
class Team {
 public:
  Team(const FilOptions& f, FilReport& rep) : f_(f), rep_(rep) {}
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;
  ~Team() { stop_all(); }

  /// Starts one QEMU per robot, each connecting to its own socket. @return empty, else the error.
  std::string launch(const Scenario& s) {
    char tmpl[] = "/tmp/eta-fil-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) return std::string("mkdtemp: ") + std::strerror(errno);
    dir_ = tmpl;
    if (access(f_.image.c_str(), R_OK) != 0) return "no robot firmware at " + f_.image + " (build the stm32f405 preset)";
    images_.resize(s.robots.size());
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      Image& im = images_[i];
      im.id = s.robots[i].id;
      im.report.id = im.id;
      im.socket_path = dir_ + "/r" + std::to_string(i) + ".sock";
      im.log_path = f_.log_dir.empty() ? "/dev/null" : f_.log_dir + "/robot" + std::to_string(im.id) + ".log";
      im.listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un a{};
      a.sun_family = AF_UNIX;
      std::snprintf(a.sun_path, sizeof a.sun_path, "%s", im.socket_path.c_str());
      if (im.listen_fd < 0 || ::bind(im.listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(im.listen_fd, 1) != 0) {
        return "cannot listen on " + im.socket_path + ": " + std::strerror(errno);
      }
      const std::string e = spawn(im);
      if (!e.empty()) return e;
    }
    for (Image& im : images_) {
      const std::string e = accept_line(im);
      if (!e.empty()) return e;
    }
    return "";
  }
  /// Waits for every image's Boot (its UART is on: what is sent before is lost). @return empty, else the error.
  std::string boot();

  Image& image(std::size_t i) { return images_[i]; }
  std::size_t size() const { return images_.size(); }
  const FilOptions& options() const { return f_; }

  /// The image stopped or broke its line: the error that names it.
  std::string gone(Image& im, const std::string& during) {
    (void)im.qemu.wait(2000);
    std::string what = im.qemu.exited() ? "its QEMU exited (" + describe_exit(im.qemu.status()) + ")" : "its serial line closed";
    return "robot " + std::to_string(im.id) + ": " + what + " during " + during +
           (f_.log_dir.empty() ? std::string() : " (see " + im.log_path + ")");
  }

  /// After the run: Quit to every image, its End report, its QEMU's exit. @return empty, else the error.
  std::string finish();


 private:
  std::string spawn(Image& im) {
    const std::string chardev = "socket,id=radio,path=" + im.socket_path;
    std::vector<std::string> args = {f_.qemu, "-M", f_.machine, "-display", "none", "-monitor", "none", "-chardev", chardev,
                                     "-serial", "chardev:radio", "-semihosting-config", "enable=on,target=native", "-icount",
                                     "shift=0", "-kernel", f_.image};
    SpawnOptions o;
    o.in = Stdio::Null;
    o.out = o.err = im.log_path == "/dev/null" ? Stdio::Null : Stdio::File;
    o.out_file = o.err_file = im.log_path;
    o.search_path = true;
    const std::string e = im.qemu.spawn(args, o);
    if (!e.empty()) return e;
    ++rep_.qemu_started;
    return "";
  }

  std::string accept_line(Image& im) {
    const double give_up = wall_s() + 30;
    for (;;) {
      pollfd p{im.listen_fd, POLLIN, 0};
      if (::poll(&p, 1, 20) > 0) break;
      if (!im.qemu.running()) {
        const int st = im.qemu.status();
        return "robot " + std::to_string(im.id) + ": QEMU exited before connecting (" + describe_exit(st) +
               (st == 127 << 8 ? ", is " + f_.qemu + " installed?" : "") + ")";
      }
      if (wall_s() > give_up) return "robot " + std::to_string(im.id) + ": QEMU did not connect within 30 s";
    }
    im.stream.fd = ::accept4(im.listen_fd, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (im.stream.fd < 0) return std::string("accept: ") + std::strerror(errno);
    im.link = std::make_unique<SerialLink>(port::ByteStream{&SocketStream::write, &SocketStream::read, &im.stream},
                                           SerialLink::Role::Host);
    return "";
  }

  void stop_all() {
    std::vector<ChildProcess*> qemus;
    for (Image& im : images_) qemus.push_back(&im.qemu);
    (void)ChildProcess::terminate_all(qemus);
    for (Image& im : images_) {
      if (im.stream.fd >= 0) close(im.stream.fd);
      if (im.listen_fd >= 0) close(im.listen_fd);
      im.stream.fd = im.listen_fd = -1;
      if (!im.socket_path.empty()) unlink(im.socket_path.c_str());
    }
    if (!dir_.empty()) rmdir(dir_.c_str());
    dir_.clear();
    int left = 0;
    for (const Image& im : images_) {
      if (im.qemu.started() && kill(im.qemu.pid(), 0) == 0) ++left;  // every QEMU is reaped above; anything else is a leak
    }
    rep_.qemu_left = left;
    rep_.robots.clear();
    for (const Image& im : images_) rep_.robots.push_back(im.report);
  }

  const FilOptions& f_;
  FilReport& rep_;
  std::string dir_;
  std::vector<Image> images_;
};

/// An image's line as request and answer: packets out, answers in; the image's frames go to the
/// medium meanwhile; any sign of trouble throws RemoteFault naming the robot.
class Line {
 public:
  Line(Team& team, Image& im) : team_(team), im_(im) {}
  template <typename M>
  void send(sitl::Type t, const M& m, const std::string& during) {
    std::uint8_t body[SerialLink::kMaxBody];
    transmit(t, body, sitl::encode(m, body, sizeof body), during);
  }
  void transmit(std::uint8_t type, const std::uint8_t* body, std::size_t len, const std::string& during) {
    SerialLink& l = *im_.link;
    const double give_up = wall_s() + team_.options().timeout_s;
    while (l.send_packet(type, body, len) != Status::Ok) {
      (void)l.poll();
      check(during, give_up);
      usleep(200);
    }
    while (!l.tx_idle()) {
      (void)l.poll();
      check(during, give_up);
      if (!l.tx_idle()) usleep(100);
    }
  }
  /// Waits for the answer of type `want`; forwards the image's frames to the medium meanwhile.
  template <typename M>
  void wait(std::uint8_t want, M& out, const std::string& during) {
    SerialLink& l = *im_.link;
    const double give_up = wall_s() + team_.options().timeout_s;
    for (;;) {
      SerialLink::Packet p;
      while (l.poll() && l.control(p)) {
        if (p.type == SerialLink::kFrame) {
          if (p.len < SerialLink::kFrameOutHeader) garbage("a frame packet without its header");
          (void)im_.medium.ops->send(im_.medium.ctx, port::get_u16(p.body), p.body + SerialLink::kFrameOutHeader,
                                  p.len - SerialLink::kFrameOutHeader);
        } else if (p.type == sitl::kFault) {
          sitl::Fault f;
          if (!sitl::decode(p, f)) garbage("a malformed Fault report");
          throw RemoteFault(fault_text(f));
        } else if (p.type == want) {
          if (!sitl::decode(p, out)) garbage("a malformed answer to " + during);
          l.pop_control();
          return;
        } else {
          garbage(std::string("an unexpected packet of type '") + static_cast<char>(p.type) + "' during " + during);
        }
        l.pop_control();
      }
      check(during, give_up);
      pollfd pf{im_.stream.fd, POLLIN, 0};
      (void)::poll(&pf, 1, 10);
    }
  }
  void check(const std::string& during, double give_up) {
    const SerialLink::Stats& st = im_.link->stats();
    if (st.malformed() > 0) {
      garbage(std::to_string(st.malformed()) + " malformed packet(s) (COBS " + std::to_string(st.bad_cobs) + ", CRC " +
              std::to_string(st.bad_crc) + ", overlong " + std::to_string(st.oversize) + ") during " + during);
    }
    if (im_.stream.eof) throw RemoteFault(team_.gone(im_, during));
    if (team_.options().stop != nullptr && *team_.options().stop != 0) throw RemoteFault("interrupted");
    if (wall_s() > give_up) {
      throw RemoteFault("robot " + std::to_string(im_.id) + ": no answer to " + during + " within " +
                        std::to_string(static_cast<int>(team_.options().timeout_s)) +
                        " s of wall-clock time (hung, and its watchdog did not fire?)");
    }
  }
  [[noreturn]] void garbage(const std::string& what) {
    throw RemoteFault("robot " + std::to_string(im_.id) + " sent garbage on its serial line: " + what);
  }
  std::string fault_text(const sitl::Fault& f) const {
    const std::string where = " in step " + std::to_string(f.step) +
                              (f.phase == sitl::kShare ? std::string(" share") : " phase " + std::to_string(f.phase));
    if (f.kind == 2) {
      return "robot " + std::to_string(im_.id) + ": watchdog" + where + ": the phase ran over " +
             std::to_string(team_.options().watchdog_minstr) + " million instructions (hung)";
    }
    return "robot " + std::to_string(im_.id) + ": hard fault" + where + " at pc " + hex(f.pc) + " (lr " + hex(f.lr) + ", CFSR " +
           hex(f.cfsr) + ", HFSR " + hex(f.hfsr) + ", BFAR " + hex(f.bfar) + ")";
  }

 private:
  Team& team_;
  Image& im_;
};

/// A robot's planner in its image: every call a request on its line, answered in lock step.
class FilRobot final : public RemoteRobot {
 public:
  FilRobot(Team& team, std::size_t index, int rounds) : team_(team), im_(team.image(index)), line_(team, im_), rounds_(rounds) {}

  Status init(port::Radio medium, const planner::PlannerSettings& s) override {
    im_.medium = medium;
    sitl::Hello h;
    h.id = im_.id;
    h.settings = s;
    h.watchdog_minstr = team_.options().watchdog_minstr;
    for (const auto& in : team_.options().inject) {
      if (in.robot == im_.id) {
        h.inject = in.kind;
        h.inject_step = in.step;
      }
    }
    line_.send(sitl::kHello, h, "Hello");
    sitl::Ready r;
    line_.wait(sitl::kReady, r, "Hello");
    im_.report.planner_bytes = r.planner_bytes;
    im_.report.stack_bytes = r.stack_bytes;
    im_.report.text = r.text;
    im_.report.data = r.data;
    im_.report.bss = r.bss;
    if (r.version != sitl::kVersion || r.config != sitl::config_fingerprint()) {
      throw RemoteFault("robot " + std::to_string(im_.id) + ": the image was built with another version or configuration (protocol " +
                        std::to_string(r.version) + ", fingerprint " + hex(r.config) + "; this host: " +
                        std::to_string(sitl::kVersion) + ", " + hex(sitl::config_fingerprint()) + ")");
    }
    step_ = 0;
    return static_cast<Status>(r.init);
  }
  Status begin_period(std::uint16_t round, const model::Robot<Scalar>& self, const model::Rect<Scalar>& box, Scalar tau) override {
    ++step_;
    phase_ = 0;
    period_instr_ = 0;
    sitl::Begin b;
    b.round = round;
    b.self = self;
    b.box = box;
    b.tau = tau;
    line_.send(sitl::kBegin, b, "Begin");
    return Status::Ok;  // the image's verdict comes with the share phase's Done
  }
  Status observe_target(const model::Target<Scalar>& t) override {
    sitl::Observe o;
    o.kind = 1;
    o.target = t;
    line_.send(sitl::kObserve, o, "Observe");
    return Status::Ok;
  }
  Status observe_obstacle(const model::Rect<Scalar>& r) override { return observe_rect(2, r); }
  Status observe_explored(const model::Rect<Scalar>& r) override { return observe_rect(3, r); }
  Status share() override {
    go(sitl::kShare);
    if (done_.begin != 0) {
      throw RemoteFault("robot " + std::to_string(im_.id) + ": begin_period refused a valid state (" +
                        eta::to_string(static_cast<Status>(done_.begin)) + ")");
    }
    return static_cast<Status>(done_.status);
  }
  /// Hands the image every frame the medium holds for it (they arrive before the phase's Go).
  std::uint32_t receive() override {
    std::uint8_t frame[256];
    std::uint8_t body[SerialLink::kMaxBody];
    std::uint32_t n = 0;
    for (;;) {
      port::RxMeta meta{};
      const std::int32_t len = im_.medium.ops->recv(im_.medium.ctx, frame, sizeof frame, &meta);
      if (len == 0) break;
      const std::size_t size = len < 0 ? 0 : SerialLink::frame_in_body(meta, frame, static_cast<std::size_t>(len), body);
      if (size == 0) continue;  // the medium keeps frames within the MTU
      line_.transmit(SerialLink::kFrame, body, size, "a frame");
      ++n;
    }
    return n;
  }
  Status plan() override { return solve_phase(0); }
  Status update() override { return solve_phase(++phase_); }
  Status exchange() override { return static_cast<Status>(done_.exchange); }  // done in the phase, as the image's schedule says
  model::Point<Scalar> next_position() const override { return done_.next; }
  const planner::Telemetry& telemetry() const override { return done_.telemetry; }
  const planner::PlanInfo& info() const override { return done_.info; }
  Span<const std::uint8_t> claims() const override { return Span<const std::uint8_t>(done_.claims, done_.claim_count); }

 private:
  Status observe_rect(std::uint8_t kind, const model::Rect<Scalar>& r) {
    sitl::Observe o;
    o.kind = kind;
    o.rect = r;
    line_.send(sitl::kObserve, o, "Observe");
    return Status::Ok;
  }
  Status solve_phase(std::uint8_t k) {
    go(k);
    im_.report.call_instructions.push_back(done_.instructions);
    period_instr_ += done_.instructions;
    if (k == rounds_) im_.report.period_instructions.push_back(period_instr_);  // the period's last solve
    return static_cast<Status>(done_.status);
  }
  void go(std::uint8_t phase) {
    sitl::Go g;
    g.phase = phase;
    g.clock_us = im_.medium.ops->now_us(im_.medium.ctx);
    line_.send(sitl::kGo, g, what(phase));
    line_.wait(sitl::kDone, done_, what(phase));
    if (done_.phase != phase) line_.garbage("a Done of phase " + std::to_string(done_.phase) + " for " + what(phase));
  }
  std::string what(std::uint8_t phase) const {
    return "step " + std::to_string(step_) + (phase == sitl::kShare ? std::string(" share") : " phase " + std::to_string(phase));
  }
  Team& team_;
  Image& im_;
  Line line_;
  const int rounds_;
  sitl::Done done_;
  int step_ = 0;
  std::uint8_t phase_ = 0;
  std::uint64_t period_instr_ = 0;
};

}  // namespace

std::string parse_fil_inject(const std::string& spec, FilOptions::Inject& out) {
  const auto colon = spec.find(':'), at = spec.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) {
    return "bad --fil-inject '" + spec + "' (expected hardfault|hang|garbage:ID@STEP)";
  }
  const std::string kind = spec.substr(0, colon);
  FilOptions::Inject in;
  if (kind == "hardfault") in.kind = sitl::Inject::HardFault;
  else if (kind == "hang") in.kind = sitl::Inject::Hang;
  else if (kind == "garbage") in.kind = sitl::Inject::Garbage;
  else return "unknown --fil-inject kind '" + kind + "' (hardfault, hang, garbage)";
  char* end = nullptr;
  const std::string id = spec.substr(colon + 1, at - colon - 1), step = spec.substr(at + 1);
  const long v = std::strtol(id.c_str(), &end, 10);
  if (id.empty() || *end != '\0' || v < 0 || v > 65534) return "--fil-inject: bad robot id in '" + spec + "'";
  const long st = std::strtol(step.c_str(), &end, 10);
  if (step.empty() || *end != '\0' || st < 1 || st > 65535) return "--fil-inject: bad step in '" + spec + "'";
  in.robot = static_cast<std::uint16_t>(v);
  in.step = static_cast<std::uint16_t>(st);
  out = in;
  return "";
}

std::string run_fil(const Scenario& s, Method m, const SimOptions& o, const FilOptions& f, MethodResult& out, FilReport& rep) {
  rep = FilReport{};
  const double t0 = wall_s();
  std::string e;
  {
    Team team(f, rep);
    e = team.launch(s);
    if (e.empty()) e = team.boot();
    if (e.empty()) {
      const RemoteFactory make = [&team, &o](std::size_t i) {
        return std::unique_ptr<RemoteRobot>(std::make_unique<FilRobot>(team, i, o.rounds));
      };
      e = run_method_remote(s, m, o, make, out);
    }
    if (e.empty()) e = team.finish();
  }
  rep.wall_s = wall_s() - t0;
  return e;
}

std::string Team::boot() {
  try {
    for (Image& im : images_) {
      Line line(*this, im);
      sitl::Boot b;
      line.wait(sitl::kBoot, b, "boot");
    }
  } catch (const RemoteFault& f) {
    return f.what();
  }
  return "";
}

std::string Team::finish() {
  try {
    for (Image& im : images_) {
      Line line(*this, im);
      line.send(sitl::kQuit, sitl::Go{}, "Quit");
      sitl::End end;
      line.wait(sitl::kEnd, end, "Quit");
      im.report.stack_used = end.stack_used;
      im.report.stack_bytes = end.stack_bytes;
      im.report.link = end.link;
    }
  } catch (const RemoteFault& f) {
    return f.what();
  }
  for (Image& im : images_) {
    if (!im.qemu.wait(10000)) return "robot " + std::to_string(im.id) + ": QEMU still running 10 s after Quit";
    if (!im.qemu.succeeded()) return "robot " + std::to_string(im.id) + ": QEMU ended with " + describe_exit(im.qemu.status()) + " after Quit";
  }
  return "";
}

}  // namespace eta::sim
