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
#include "instruction_clock.hpp"

namespace {
constexpr int kInstances = 200;

eta::milp::Problem<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz> g_problem;
eta::milp::Workspace<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz, eta::kMilpMaxNodes> g_workspace;
std::uint64_t g_instr[kInstances];

using eta::bench::kInstrPerTick;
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
  return (ticks() - t0) * kInstrPerTick;
}

int main() {
  eta::bench::clock_start();
  std::printf("calibration: a 2,000,000-instruction loop counts %lu\n", static_cast<unsigned long>(calibrate()));
  std::printf("seed status nodes pivots instructions\n");
  int n = 0;
  for (int seed = 1; seed <= kInstances; ++seed) {
    auto p = g_problem.view();
    if (eta::sim::random_milp(static_cast<std::uint64_t>(seed), eta::sim::RandomMilpShape{}, p) != eta::Status::Ok) continue;
    const eta::milp::Settings<float> settings;
    const std::uint64_t t0 = ticks();
    const eta::milp::Result<float> r = eta::milp::solve(p, g_workspace.view(), settings);
    const std::uint64_t t1 = ticks();
    g_instr[n++] = (t1 - t0) * kInstrPerTick;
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
