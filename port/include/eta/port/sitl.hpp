// Firmware in the loop: the control messages between a robot image and its medium, carried as
// SerialLink packets on the robot's serial line beside its radio frames. The medium is the
// world and the clock: it sets the robot up (Hello), gives it each period's sensing (Begin,
// Observe) and each phase boundary (Go); the robot answers every Go with Done once its work of
// that phase is finished (lock step: virtual time, so a run is the same on a loaded machine).
//
//   medium -> robot                            robot -> medium
//                                              Boot   (once its UART receives: a line drops
//                                                     what arrives before)
//   Hello  id, settings, fault to inject       Ready  versions, sizes
//   Begin  round, own true state, box, tau     (nothing)
//   Observe one target / obstacle / explored   (nothing)
//   Go     phase kShare: share()               Frame packets, then Done
//          phase 0: receive, plan, exchange    (exchange only while a round is left)
//          phase k: receive, update, exchange
//   Quit                                       End    stack high-water mark, line statistics
//                                              Fault  a hard fault or the watchdog, at any time
//
// Hello carries a fingerprint of the compile-time configuration: a robot built with other
// capacities refuses to plan (Ready.init = InvalidArgument) instead of planning differently.
// Every message is fields() of its struct: one list serves encode and decode, on both ends.
// Scalars travel as their bit patterns (sizeof(Scalar) bytes): the robot plans on the exact
// floats the host simulator would.
#pragma once
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "eta/detail/hash.hpp"
#include "eta/planner/planner.hpp"
#include "eta/port/serial_link.hpp"

namespace eta::port::sitl {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "fields travel in the byte order of both ends: little-endian");

inline constexpr std::uint8_t kVersion = 4;  ///< 4: Hello carries PlannerSettings::exploration

/// The compile-time configuration both ends must share to plan the same (capacities, MTU, scalar).
constexpr std::uint32_t config_fingerprint() noexcept {
  const std::size_t v[] = {kMaxRobots, kMaxNeighbours, kMaxTargets, kMaxObstacles, kMaxExplored, kMilpMaxRows,
                           kMilpMaxCols, kMilpMaxNnz, kMilpMaxNodes, kMtu, kPolygonSides, sizeof(Scalar), kWireAuth ? 1u : 0u};
  detail::Fnv1a32 h;  // over the values' low 32 bits
  for (std::size_t x : v) h.word_le(static_cast<std::uint32_t>(x));
  return h.value;
}
inline constexpr std::uint8_t kShare = 0xFF;  ///< Go's phase at the start of a period

enum Type : std::uint8_t {
  kBoot = 'U', kHello = 'H', kReady = 'R', kBegin = 'B', kObserve = 'O', kGo = 'G', kDone = 'D', kQuit = 'Q', kEnd = 'E', kFault = 'X'
};

/// A misbehaviour the image is told to show (the launcher's fault tests): from period `step` on.
enum class Inject : std::uint8_t { None = 0, HardFault, Hang, Garbage };

struct Boot {
  std::uint8_t version = kVersion;
};
struct Hello {
  std::uint8_t version = kVersion;
  std::uint32_t config = config_fingerprint();
  std::uint16_t id = 0;
  planner::PlannerSettings settings{};
  Inject inject = Inject::None;
  std::uint16_t inject_step = 0;
  std::uint32_t watchdog_minstr = 4000;  ///< a phase's budget [million instructions] before the watchdog fires
};
struct Ready {
  std::uint8_t version = kVersion;
  std::uint32_t config = config_fingerprint();
  std::int8_t init = 0;              ///< the planner's init() status (InvalidArgument: another version or configuration)
  std::uint32_t planner_bytes = 0;   ///< sizeof the image's planner
  std::uint32_t stack_bytes = 0;     ///< the image's stack region
  std::uint32_t text = 0, data = 0, bss = 0;  ///< the image's sections [bytes] (from its linker symbols)
};
struct Begin {
  std::uint16_t round = 0;
  model::Robot<Scalar> self{};
  model::Rect<Scalar> box{};
  Scalar tau = 0;
};
struct Observe {
  std::uint8_t kind = 1;  ///< 1 target, 2 obstacle, 3 explored
  model::Target<Scalar> target{};
  model::Rect<Scalar> rect{};
};
struct Go {
  std::uint8_t phase = kShare;
  std::uint64_t clock_us = 0;  ///< the medium's clock: the radio's now_us() until the next Go
};
struct Done {
  std::uint8_t phase = kShare;
  std::int8_t begin = 0;            ///< begin_period() (phase kShare; Ok otherwise)
  std::int8_t status = 0;           ///< share(), plan() or update()
  std::int8_t exchange = 0;         ///< exchange() (Ok when the phase has none)
  std::uint32_t received = 0;       ///< frames receive() accepted
  std::uint64_t instructions = 0;   ///< spent in plan() / update() [instructions]
  model::Point<Scalar> next{};      ///< next_position()
  std::uint8_t claim_count = 0;
  std::uint8_t claims[kMaxTargets] = {};
  planner::Telemetry telemetry{};
  planner::PlanInfo info{};
};
struct End {
  std::uint32_t stack_used = 0;     ///< high-water mark of the painted stack [bytes]
  std::uint32_t stack_bytes = 0;
  SerialLink::Stats link{};
};
struct Fault {
  std::uint8_t kind = 0;  ///< 1 hard fault, 2 watchdog
  std::uint32_t pc = 0, lr = 0, cfsr = 0, hfsr = 0, bfar = 0;
  std::uint16_t step = 0;
  std::uint8_t phase = 0;
};

/// Field-list visitors: Writer encodes into a buffer, Reader decodes; ok() says whether every
/// field fit (a short or long body is refused, never read past).
class Writer {
 public:
  Writer(std::uint8_t* out, std::size_t cap) noexcept : p_(out), cap_(cap) {}
  template <typename T>
  void operator()(const T& v) noexcept {
    if constexpr (std::is_enum_v<T>) {
      (*this)(static_cast<std::underlying_type_t<T>>(v));
    } else if constexpr (std::is_same_v<T, bool>) {
      (*this)(static_cast<std::uint8_t>(v ? 1 : 0));
    } else {
      static_assert(std::is_arithmetic_v<T>, "fields are numbers");
      if (n_ + sizeof(T) > cap_) {
        ok_ = false;
        return;
      }
      std::memcpy(p_ + n_, &v, sizeof(T));  // both ends are little-endian (static_assert above)
      n_ += sizeof(T);
    }
  }
  bool ok() const noexcept { return ok_; }
  std::size_t size() const noexcept { return n_; }

 private:
  std::uint8_t* p_;
  std::size_t cap_, n_ = 0;
  bool ok_ = true;
};

class Reader {
 public:
  Reader(const std::uint8_t* in, std::size_t len) noexcept : p_(in), len_(len) {}
  template <typename T>
  void operator()(T& v) noexcept {
    if constexpr (std::is_enum_v<T>) {
      std::underlying_type_t<T> u{};
      (*this)(u);
      v = static_cast<T>(u);
    } else if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t u = 0;
      (*this)(u);
      v = u != 0;
    } else {
      if (n_ + sizeof(T) > len_) {
        ok_ = false;
        return;
      }
      std::memcpy(&v, p_ + n_, sizeof(T));
      n_ += sizeof(T);
    }
  }
  bool ok() const noexcept { return ok_ && n_ == len_; }

 private:
  const std::uint8_t* p_;
  std::size_t len_, n_ = 0;
  bool ok_ = true;
};

template <typename IO, typename T>
void point(IO& io, model::Point<T>& p) { io(p.x); io(p.y); }
template <typename IO, typename T>
void rect(IO& io, model::Rect<T>& r) { point(io, r.lo); point(io, r.hi); }

template <typename IO> void fields(IO& io, Boot& m) { io(m.version); }
template <typename IO> void fields(IO& io, Hello& m) {
  io(m.version); io(m.config); io(m.id);
  planner::PlannerSettings& s = m.settings;
  milp::Settings<Scalar>& solver = s.tuning.solver;
  io(s.mode); io(s.rounds); io(s.neighbours); io(solver.max_nodes); io(solver.max_iterations);
  io(s.tuning.search_evaluations); io(solver.dive_period); io(solver.heuristic_pivot_percent);
  io(solver.improve_incumbent); io(s.local_targets); io(s.local_explored); io(s.exploration);
  io(s.budget.pivots); io(s.budget.scorings);
  io(s.weights.alpha); io(s.weights.beta); io(s.weights.gamma); io(s.weights.delta); io(s.max_hops); io(s.authenticate);
  for (auto& b : s.key.bytes) io(b);
  io(m.inject); io(m.inject_step); io(m.watchdog_minstr);
}
template <typename IO> void fields(IO& io, Ready& m) {
  io(m.version); io(m.config); io(m.init); io(m.planner_bytes); io(m.stack_bytes); io(m.text); io(m.data); io(m.bss);
}
template <typename IO> void fields(IO& io, Begin& m) {
  io(m.round); io(m.self.id); point(io, m.self.pos); io(m.self.speed); io(m.self.sensing); io(m.self.comm);
  rect(io, m.box); io(m.tau);
}
template <typename IO> void fields(IO& io, Observe& m) {
  io(m.kind);
  if (m.kind == 1) {
    io(m.target.id); point(io, m.target.pos); io(m.target.required);
  } else {
    rect(io, m.rect);
  }
}
template <typename IO> void fields(IO& io, Go& m) { io(m.phase); io(m.clock_us); }
template <typename IO> void fields(IO& io, Done& m) {
  io(m.phase); io(m.begin); io(m.status); io(m.exchange); io(m.received); io(m.instructions); point(io, m.next);
  io(m.claim_count);
  for (std::size_t k = 0; k < m.claim_count && k < kMaxTargets; ++k) io(m.claims[k]);
  planner::Telemetry& t = m.telemetry;
  io(t.frames_sent); io(t.bytes_sent); io(t.send_errors); io(t.frames_received);
  for (auto& d : t.dropped) io(d);
  io(t.solves);
  for (auto& s : t.status) io(s);
  io(t.nodes_total); io(t.nodes_max); io(t.pivots_total); io(t.pivots_max); io(t.shrinks); io(t.factorizations);
  io(t.forced_factorizations); io(t.factor_peak); io(t.fallbacks);
  planner::OverflowCounts::each(t.overflow, [&io](const char*, std::uint32_t& v) { io(v); });
  planner::PlanInfo& i = m.info;
  io(i.status); io(i.local_robots); io(i.local_targets); io(i.stats.binaries); io(i.stats.binaries_naive);
  io(i.stats.rows); io(i.stats.cols); io(i.weights.alpha); io(i.weights.beta); io(i.weights.gamma); io(i.weights.delta);
  io(i.nodes); io(i.pivots); io(i.objective); io(i.bound); io(i.world); io(i.chosen_from); io(i.resolved_alone);
}
template <typename IO> void fields(IO& io, End& m) {
  io(m.stack_used); io(m.stack_bytes);
  SerialLink::Stats& s = m.link;
  io(s.packets_in); io(s.packets_out); io(s.bad_cobs); io(s.bad_crc); io(s.oversize); io(s.bad_frame);
  io(s.frames_dropped); io(s.tx_full);
}
template <typename IO> void fields(IO& io, Fault& m) {
  io(m.kind); io(m.pc); io(m.lr); io(m.cfsr); io(m.hfsr); io(m.bfar); io(m.step); io(m.phase);
}

/// Encodes m into body[cap]. @return its length, 0 when it does not fit.
template <typename M>
std::size_t encode(const M& m, std::uint8_t* body, std::size_t cap) noexcept {
  Writer w(body, cap);
  fields(w, const_cast<M&>(m));  // the Writer only reads
  return w.ok() ? w.size() : 0;
}
/// Encodes m as a packet of type `type` on the link. @return the link's status (NoBufs: m does
/// not fit a packet).
template <typename M>
Status send(SerialLink& link, Type type, const M& m) noexcept {
  std::uint8_t body[SerialLink::kMaxBody];
  const std::size_t n = encode(m, body, sizeof body);
  return n == 0 ? Status::NoBufs : link.send_packet(type, body, n);
}
/// Decodes a packet body into m. @return false when the body is not exactly one M.
template <typename M>
bool decode(const SerialLink::Packet& p, M& m) noexcept {
  Reader r(p.body, p.len);
  fields(r, m);
  return r.ok();
}

}  // namespace eta::port::sitl
