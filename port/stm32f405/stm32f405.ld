/* STM32F405 (netduinoplus2 in QEMU): 1 MiB flash at 0x08000000 (aliased at 0x0, where the core
 * fetches its vectors), 128 KiB SRAM at 0x20000000. The 64 KiB CCM at 0x10000000 is not used:
 * QEMU 7.2's netduinoplus2 does not model it (an access faults), and the image fits without it.
 * The stack takes the top of SRAM; ETA_STACK_RESERVE bytes of it are guaranteed at link time. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
ETA_STACK_RESERVE = 8K;
INCLUDE sections.ld
