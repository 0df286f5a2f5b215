// The benchmarks' clock: instructions retired on the emulated MCU (QEMU -icount shift=0: virtual
// time advances 1 ns per instruction, deterministically), nanoseconds on the host.
//   Arm: SysTick on the processor clock, ETA_MCU_INSTR_PER_TICK / ETA_MCU_INSTR_PER_TICK_DEN
//     instructions per tick (1 GHz of virtual instructions / the board's SysTick clock: 40 at
//     25 MHz on mps2-an386 and an500, 125/21 at 168 MHz on the stm32f405); the image defines
//     SysTick_Handler with ETA_INSTRUCTION_CLOCK_ISR.
//   RISC-V: the minstret counter (QEMU derives it from icount), one tick per instruction.
// Include once per image: it defines the clock's state.
#pragma once
#include <cstdint>

namespace eta::bench {

#if defined(__arm__)
#ifndef ETA_MCU_INSTR_PER_TICK
#error "ETA_MCU_INSTR_PER_TICK: the board's instructions per SysTick tick (set by the board's CMake)"
#endif
#ifndef ETA_MCU_INSTR_PER_TICK_DEN
#define ETA_MCU_INSTR_PER_TICK_DEN 1
#endif
/// Instructions in n ticks of the clock (rounded down: within one tick).
constexpr std::uint64_t instructions(std::uint64_t n) { return n * ETA_MCU_INSTR_PER_TICK / ETA_MCU_INSTR_PER_TICK_DEN; }
constexpr const char* kClockUnit = "instructions";
inline volatile std::uint32_t g_systick_wraps = 0;
inline volatile std::uint32_t& systick_reg(std::uintptr_t a) { return *reinterpret_cast<volatile std::uint32_t*>(a); }
inline void clock_start() {
  systick_reg(0xE000E014) = 0x00FFFFFF;  // SYST_RVR: full 24-bit period
  systick_reg(0xE000E018) = 0;           // SYST_CVR
  systick_reg(0xE000E010) = 7;           // SYST_CSR: enable, interrupt, processor clock
  while (systick_reg(0xE000E018) == 0) {  // the first reload (from the cleared value) raises no interrupt
  }
}
/// Ticks since clock_start(); instructions() converts them.
inline std::uint64_t ticks() {
  for (;;) {
    const std::uint32_t w = g_systick_wraps;
    const std::uint32_t cvr = systick_reg(0xE000E018);
    if (w == g_systick_wraps) return (static_cast<std::uint64_t>(w) << 24) + (0x00FFFFFFu - cvr);
  }
}
#define ETA_INSTRUCTION_CLOCK_ISR \
  extern "C" void SysTick_Handler() { eta::bench::g_systick_wraps = eta::bench::g_systick_wraps + 1; }
#elif defined(__riscv)
constexpr std::uint64_t instructions(std::uint64_t n) { return n; }
constexpr const char* kClockUnit = "instructions";
inline void clock_start() {}
inline std::uint64_t ticks() {
  for (;;) {
    std::uint32_t hi = 0, lo = 0, hi2 = 0;
    __asm volatile(".option push\n .option arch, +zicsr\n csrr %0, minstreth\n csrr %1, minstret\n csrr %2, minstreth\n .option pop"
                   : "=r"(hi), "=r"(lo), "=r"(hi2));
    if (hi == hi2) return (static_cast<std::uint64_t>(hi) << 32) | lo;
  }
}
#define ETA_INSTRUCTION_CLOCK_ISR
#else
}  // namespace eta::bench
#include <ctime>
namespace eta::bench {
constexpr std::uint64_t instructions(std::uint64_t n) { return n; }
constexpr const char* kClockUnit = "ns";
inline void clock_start() {}
inline std::uint64_t ticks() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000u + static_cast<std::uint64_t>(t.tv_nsec);
}
#define ETA_INSTRUCTION_CLOCK_ISR
#endif

}  // namespace eta::bench
