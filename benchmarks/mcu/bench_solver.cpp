// eta_mcu_bench: the solver on the emulated MCU (run with -icount shift=0: instructions are
// counted deterministically, instruction_clock.hpp).
// Solves the same seeded random local-shaped MILPs as the host benchmark (float, default local
// capacity) and prints one line per instance plus a summary. A report, never a pass/fail.
#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "eta/config.hpp"
#include "eta/milp/solver.hpp"
#include "eta/sim/random_milp.hpp"
#include "eta/wire/codec.hpp"
#include "instruction_clock.hpp"

namespace {
constexpr int kInstances = 200;

eta::milp::Problem<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz> g_problem;
eta::milp::Workspace<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz, eta::kMilpMaxNodes> g_workspace;
std::uint64_t g_instr[kInstances];

using eta::bench::instructions;
using eta::bench::ticks;
}  // namespace

ETA_INSTRUCTION_CLOCK_ISR

/// Instructions counted for a loop of exactly 2 x 1,000,000 instructions (subs + bne).
std::uint64_t calibrate() {
  const std::uint64_t t0 = ticks();
  std::uint32_t count = 1000000;
#if defined(__arm__)
  __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(count) : : "cc");
#else
  __asm volatile("1: addi %0, %0, -1\n bnez %0, 1b" : "+r"(count));
#endif
  return instructions(ticks() - t0);
}

/// Frame authentication: instructions to build and tag a State frame, to parse and verify it, and
/// a full-MTU tag (the MAC alone), each the mean of 100 repetitions.
void bench_auth() {
  eta::wire::AuthKey key;
  for (std::uint8_t i = 0; i < eta::wire::kAuthKeyBytes; ++i) key.bytes[i] = i;
  static std::uint8_t frame[eta::kMtu], plain[eta::kMtu];
  volatile std::size_t sink = 0;
  const eta::wire::StateMsg st{{1.5f, 2.5f}, 1, 1.5f, 4};
  auto build = [&](const eta::wire::AuthKey* k) {
    eta::wire::FrameWriter w(k != nullptr ? frame : plain, eta::kMtu, k);
    w.begin(eta::wire::Header{eta::wire::kVersion, eta::wire::MsgType::State, 1, 2, 3});
    (void)w.put_state(st);
    return w.finish();
  };
  auto mean = [](std::uint64_t t0, std::uint64_t t1) { return static_cast<unsigned long>(instructions(t1 - t0) / 100); };
  std::uint64_t t0 = ticks();
  for (int r = 0; r < 100; ++r) sink = sink + build(nullptr);
  std::uint64_t t1 = ticks();
  for (int r = 0; r < 100; ++r) sink = sink + build(&key);
  std::uint64_t t2 = ticks();
  const std::size_t len = build(&key), plain_len = build(nullptr);
  for (int r = 0; r < 100; ++r) {
    eta::wire::FrameView v;
    sink = sink + (eta::wire::parse_frame(frame, len, v) == eta::wire::Drop::None && eta::wire::authentic(v, key) ? 1u : 0u);
  }
  std::uint64_t t3 = ticks();
  for (int r = 0; r < 100; ++r) {
    eta::wire::FrameView v;
    sink = sink + (eta::wire::parse_frame(plain, plain_len, v) == eta::wire::Drop::None ? 1u : 0u);
  }
  std::uint64_t t4 = ticks();
  for (int r = 0; r < 100; ++r) sink = sink + static_cast<std::size_t>(eta::wire::siphash24(key, frame, eta::kMtu - 10) & 1u);
  std::uint64_t t5 = ticks();
  std::printf("auth: State frame built plain %lu, built and tagged %lu instructions (%u + %u bytes)\n", mean(t0, t1),
              mean(t1, t2), static_cast<unsigned>(len - eta::wire::kTagBytes), static_cast<unsigned>(eta::wire::kTagBytes));
  std::printf("auth: parsed and verified %lu instructions (a plain frame parsed: %lu); tag of %u bytes %lu\n",
              mean(t2, t3), mean(t3, t4), static_cast<unsigned>(eta::kMtu - 10), mean(t4, t5));
}

int main() {
  eta::bench::clock_start();
  std::printf("calibration: a 2,000,000-instruction loop counts %lu\n", static_cast<unsigned long>(calibrate()));
  bench_auth();
  std::printf("seed status nodes pivots instructions\n");
  int n = 0;
  for (int seed = 1; seed <= kInstances; ++seed) {
    auto p = g_problem.view();
    if (eta::sim::random_milp(static_cast<std::uint64_t>(seed), eta::sim::RandomMilpShape{}, p) != eta::Status::Ok) continue;
    const eta::milp::Settings<float> settings;
    const std::uint64_t t0 = ticks();
    const eta::milp::Result<float> r = eta::milp::solve(p, g_workspace.view(), settings);
    const std::uint64_t t1 = ticks();
    g_instr[n++] = instructions(t1 - t0);
    std::printf("%d %s %lu %lu %lu\n", seed, eta::milp::to_string(r.status), static_cast<unsigned long>(r.nodes),
                static_cast<unsigned long>(r.iterations), static_cast<unsigned long>(g_instr[n - 1]));
  }
  std::sort(g_instr, g_instr + n);
  const std::uint64_t med = g_instr[n / 2], p90 = g_instr[(n * 9) / 10], mx = g_instr[n - 1];
  std::printf("instances %d\n", n);
  std::printf("mcu_instructions_median %lu\nmcu_instructions_p90 %lu\nmcu_instructions_max %lu\n",
              static_cast<unsigned long>(med), static_cast<unsigned long>(p90), static_cast<unsigned long>(mx));
  std::printf("at 168 MHz, one instruction per cycle (an optimistic assumption: loads, FPU and branches\n"
              "often take more): median %.3f ms, p90 %.3f ms, max %.3f ms\n",
              static_cast<double>(med) / 168e3, static_cast<double>(p90) / 168e3, static_cast<double>(mx) / 168e3);
  return 0;
}
