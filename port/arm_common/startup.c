/* Minimal start-up of the Arm Cortex-M boards (mps2-an386/an500, stm32f405): vector table,
 * .data copy, FPU enable, then either newlib's _start (semihosted test images, which also
 * clears .bss and runs constructors) or, for the production image, .bss cleared, the static
 * constructors (.preinit_array, .init_array: a static Planner wires its views there), then main.
 * ETA_EXIT_SEMIHOSTING (a check build only) reports main's result to QEMU.
 * The board sets ETA_BOARD_IRQS (external interrupt vectors after the 16 of the core) and may
 * set ETA_BOARD_USART1_IRQ (the vector of USART1_IRQHandler). An image overrides any of the
 * weak handlers below by defining it. */
#include <stdint.h>

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__, __StackTop;
int main(void);
typedef void (*Init)(void);
extern Init __preinit_array_start[], __preinit_array_end[], __init_array_start[], __init_array_end[];
#ifdef ETA_START_NEWLIB
void _start(void) __attribute__((noreturn));
#endif

void Reset_Handler(void) __attribute__((noreturn));
void Default_Handler(void) __attribute__((noreturn));
/* External interrupts the board leaves unnamed have no handler (0): none is ever enabled.
 * An image may define its own handlers (the benchmarks count SysTick wraps; the robot firmware
 * reports a hard fault on its serial line, reads its UART in USART1_IRQHandler). */
void HardFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));
void USART1_IRQHandler(void) __attribute__((weak, alias("Default_Handler")));
#ifndef ETA_BOARD_IRQS
#define ETA_BOARD_IRQS 0
#endif

void Default_Handler(void) {
  for (;;) {
  }
}

void Reset_Handler(void) {
  const uint32_t* src = &__etext;
  for (uint32_t* dst = &__data_start__; dst < &__data_end__;) *dst++ = *src++;
  /* CP10/CP11 full access: the FPU must be on before any float instruction. */
  *(volatile uint32_t*)0xE000ED88u |= (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");
#ifdef ETA_START_NEWLIB
  _start();
#else
  for (uint32_t* dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
  for (Init* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (Init* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  const int rc = main();
#ifdef ETA_EXIT_SEMIHOSTING
  /* SYS_EXIT_EXTENDED (0x20): ADP_Stopped_ApplicationExit with the exit code. */
  volatile uint32_t block[2] = {0x20026u, (uint32_t)rc};
  register uint32_t r0 __asm("r0") = 0x20u;
  register volatile uint32_t* r1 __asm("r1") = block;
  __asm volatile("bkpt 0xab" : : "r"(r0), "r"(r1) : "memory");
#else
  (void)rc;
#endif
  for (;;) {
  }
#endif
}

typedef void (*Vector)(void);
__attribute__((section(".isr_vector"), used)) const Vector g_vectors[16 + ETA_BOARD_IRQS] = {
    (Vector)(uintptr_t)&__StackTop, Reset_Handler, Default_Handler, HardFault_Handler,
    Default_Handler, Default_Handler, Default_Handler, 0, 0, 0, 0, Default_Handler,
    Default_Handler, 0, Default_Handler, SysTick_Handler,
#ifdef ETA_BOARD_USART1_IRQ
    [16 + ETA_BOARD_USART1_IRQ] = USART1_IRQHandler,
#endif
};
