// eta_fil_robot: the robot firmware of the firmware-in-the-loop team (one image, one QEMU
// netduinoplus2 per robot). It plans with a static Planner<DefaultConfig> on its own radio port:
// SerialLink over USART1, to the medium (sim_host's eta_team --port m4), which is also its world
// and its clock (eta/port/sitl.hpp). The period loop is docs/porting.md's schedule, one step
// per phase boundary the medium announces:
//   Begin + Observe     begin_period(), observe_*()
//   Go share            share()
//   Go 0                receive(), plan(), exchange()
//   Go k (1..rounds)    receive(), update(), exchange() while a round is left
// Between messages the core sleeps (WFI with interrupts masked: a byte that arrives after the
// check still wakes it); the UART interrupt takes the bytes. Each phase's work runs
// under the instruction clock (SysTick, QEMU -icount shift=0), which is also its watchdog: a
// phase over its budget of instructions reports a Fault and stops the image. A hard fault
// reports the stacked pc and the fault registers. The stack is painted at start; End reports
// its high-water mark.
#include <cstdint>
#include <cstring>

#include "eta/planner/planner.hpp"
#include "eta/port/serial_link.hpp"
#include "eta/port/sitl.hpp"
#include "instruction_clock.hpp"
#include "usart.hpp"

extern "C" std::uint32_t __StackLimit, __StackTop, __bss_start__, __bss_end__, __data_start__, __data_end__, __etext;

namespace {

using eta::Status;
using eta::port::SerialLink;
namespace sitl = eta::port::sitl;
namespace board = eta::port::stm32f405;

constexpr std::uint32_t kPaint = 0xC0FFEE11u;

eta::planner::Planner<eta::planner::DefaultConfig> g_planner;
SerialLink g_link(board::usart1_stream(), SerialLink::Role::Device);
sitl::Hello g_hello;
std::uint16_t g_period = 0;   ///< periods begun since the last Hello
std::int8_t g_begin = 0;      ///< this period's begin_period() status
// The watchdog: armed during a phase's work, in SysTick wraps of the instruction clock.
volatile bool g_armed = false;
volatile std::uint8_t g_phase = 0;
volatile std::uint64_t g_budget_ticks = 0;

/// Semihosting SYS_EXIT_EXTENDED: QEMU exits with `code`.
[[noreturn]] void exit_qemu(std::uint32_t code) {
  volatile std::uint32_t block[2] = {0x20026u, code};  // ADP_Stopped_ApplicationExit, the code
  __asm volatile("movs r0, #0x20\n mov r1, %0\n bkpt 0xab" : : "r"(block) : "r0", "r1", "memory");
  for (;;) {
  }
}

/// A Fault packet straight to the UART (no ring: called where interrupts may not run).
[[noreturn]] void report_fault(sitl::Fault f) {
  f.step = g_period;
  f.phase = g_phase;
  std::uint8_t body[64];
  std::uint8_t enc[SerialLink::kMaxEncoded];
  const std::size_t n = SerialLink::encode_packet(sitl::kFault, body, sitl::encode(f, body, sizeof body), enc);
  const std::uint8_t delimiter = 0;
  board::usart1_write_blocking(&delimiter, 1);  // ends whatever partial packet was on the line
  board::usart1_write_blocking(enc, n);
  exit_qemu(3);
}

void paint_stack() {
  std::uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = &__StackLimit; p < sp - 16; ++p) *p = kPaint;
}

std::uint32_t stack_used() {
  const std::uint32_t* p = &__StackLimit;
  while (p < &__StackTop && *p == kPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__StackTop) - reinterpret_cast<std::uintptr_t>(p));
}

std::uint32_t stack_bytes() {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__StackTop) -
                                    reinterpret_cast<std::uintptr_t>(&__StackLimit));
}

void arm_watchdog(std::uint8_t phase) {
  g_phase = phase;
  // Million instructions -> SysTick ticks (instructions per tick: ETA_MCU_INSTR_PER_TICK / _DEN).
  g_budget_ticks = static_cast<std::uint64_t>(g_hello.watchdog_minstr) * 1000000u * ETA_MCU_INSTR_PER_TICK_DEN /
                   ETA_MCU_INSTR_PER_TICK;
  eta::bench::g_systick_wraps = 0;
  eta::bench::clock_start();  // counting from 0: the phase's count does not depend on idle time
  g_armed = true;
}
void disarm_watchdog() {
  g_armed = false;
  eta::bench::systick_reg(0xE000E010) = 0;  // SysTick off while idle: no wake-ups, no virtual time
}

/// The injected misbehaviours of the launcher's fault tests (from period inject_step on).
void maybe_misbehave() {
  if (g_hello.inject == sitl::Inject::None || g_period < g_hello.inject_step) return;
  switch (g_hello.inject) {
    case sitl::Inject::HardFault:
      *reinterpret_cast<volatile std::uint32_t*>(0xFFFFFFF0u) = 1;  // no memory there: a bus fault, escalated
      break;
    case sitl::Inject::Hang:
      for (;;) {
      }
    case sitl::Inject::Garbage: {
      std::uint8_t junk[48];
      std::uint32_t x = 0x9E3779B9u;
      for (auto& b : junk) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        b = static_cast<std::uint8_t>(x | 1u);  // no zero: one long undecodable packet
      }
      board::usart1_write_blocking(junk, sizeof junk);
      const std::uint8_t end = 0;
      board::usart1_write_blocking(&end, 1);
      break;
    }
    case sitl::Inject::None:
      break;
  }
}

void on_hello(const SerialLink::Packet& p) {
  sitl::Ready r;
  r.planner_bytes = sizeof g_planner;
  r.stack_bytes = stack_bytes();
  auto span = [](const std::uint32_t& a, const std::uint32_t& b) {
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&b) - reinterpret_cast<std::uintptr_t>(&a));
  };
  r.text = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__etext) - 0x08000000u);  // flash from its origin
  r.data = span(__data_start__, __data_end__);
  r.bss = span(__bss_start__, __bss_end__);
  sitl::Hello h;
  if (!sitl::decode(p, h) || h.version != sitl::kVersion || h.config != sitl::config_fingerprint()) {
    r.init = static_cast<std::int8_t>(Status::InvalidArgument);
  } else {
    g_hello = h;
    g_period = 0;
    r.init = static_cast<std::int8_t>(g_planner.init(g_link.radio(), h.settings));
  }
  (void)sitl::send(g_link, sitl::kReady, r);
}

void on_begin(const SerialLink::Packet& p) {
  sitl::Begin b;
  if (!sitl::decode(p, b)) {
    g_begin = static_cast<std::int8_t>(Status::InvalidArgument);
    return;
  }
  ++g_period;
  g_begin = static_cast<std::int8_t>(g_planner.begin_period(b.round, b.self, b.box, b.tau));
}

void on_observe(const SerialLink::Packet& p) {
  sitl::Observe o;
  if (!sitl::decode(p, o)) return;
  if (o.kind == 1) {
    (void)g_planner.observe_target(o.target);
  } else if (o.kind == 2) {
    (void)g_planner.observe_obstacle(o.rect);
  } else {
    (void)g_planner.observe_explored(o.rect);
  }
}

void on_go(const SerialLink::Packet& p) {
  sitl::Go g;
  if (!sitl::decode(p, g)) return;
  g_link.set_clock(g.clock_us);
  sitl::Done d;
  d.phase = g.phase;
  arm_watchdog(g.phase);
  maybe_misbehave();
  const std::uint8_t rounds = g_hello.settings.rounds;
  if (g.phase == sitl::kShare) {
    d.begin = g_begin;
    d.status = static_cast<std::int8_t>(g_planner.share());
  } else {
    d.received = g_planner.receive();
    const std::uint64_t t0 = eta::bench::ticks();
    d.status = static_cast<std::int8_t>(g.phase == 0 ? g_planner.plan() : g_planner.update());
    d.instructions = eta::bench::instructions(eta::bench::ticks() - t0);
    if (g.phase < rounds) d.exchange = static_cast<std::int8_t>(g_planner.exchange());
  }
  disarm_watchdog();
  d.next = g_planner.next_position();
  const auto claims = g_planner.claims();
  d.claim_count = static_cast<std::uint8_t>(claims.size());
  for (std::size_t k = 0; k < claims.size(); ++k) d.claims[k] = claims[k];
  d.telemetry = g_planner.telemetry();
  d.info = g_planner.info();
  (void)sitl::send(g_link, sitl::kDone, d);
}

[[noreturn]] void on_quit() {
  sitl::End e;
  e.stack_used = stack_used();
  e.stack_bytes = stack_bytes();
  e.link = g_link.stats();
  (void)sitl::send(g_link, sitl::kEnd, e);
  while (!g_link.tx_idle()) (void)g_link.poll();
  exit_qemu(0);
}

}  // namespace

extern "C" void SysTick_Handler() {
  eta::bench::g_systick_wraps = eta::bench::g_systick_wraps + 1;
  if (g_armed && (static_cast<std::uint64_t>(eta::bench::g_systick_wraps) << 24) > g_budget_ticks) {
    sitl::Fault f;
    f.kind = 2;
    report_fault(f);
  }
}

/// The core's exception frame (r0-r3, r12, lr, pc, xpsr) is on the stack the fault used.
extern "C" void hard_fault_report(const std::uint32_t* frame) {
  sitl::Fault f;
  f.kind = 1;
  f.lr = frame[5];
  f.pc = frame[6];
  f.cfsr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED28u);
  f.hfsr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED2Cu);
  f.bfar = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED38u);
  report_fault(f);
}

extern "C" __attribute__((naked)) void HardFault_Handler() {
  __asm volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "b hard_fault_report\n");
}

int main() {
  paint_stack();
  board::usart1_init();
  (void)sitl::send(g_link, sitl::kBoot, sitl::Boot{});  // the medium sends nothing before this
  for (;;) {
    __asm volatile("cpsid i" ::: "memory");
    if (!g_link.poll() && board::usart1_rx_empty()) __asm volatile("wfi" ::: "memory");
    __asm volatile("cpsie i" ::: "memory");
    SerialLink::Packet p;
    if (!g_link.control(p)) continue;
    switch (p.type) {
      case sitl::kHello: on_hello(p); break;
      case sitl::kBegin: on_begin(p); break;
      case sitl::kObserve: on_observe(p); break;
      case sitl::kGo: on_go(p); break;
      case sitl::kQuit: on_quit();
      default: break;  // unknown: ignored (counted by the medium as no answer)
    }
    g_link.pop_control();
  }
}
