/* The sections of every Arm board's image (INCLUDEd after the board's MEMORY, which names
 * FLASH and RAM; the board may set ETA_STACK_RESERVE, the bytes kept free for the stack). */
ENTRY(Reset_Handler)

SECTIONS
{
  .text :
  {
    KEEP(*(.isr_vector))
    *(.text*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array*)) PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH
  . = ALIGN(4);
  __etext = .;

  .data : AT(__etext)
  {
    __data_start__ = .;
    *(.data*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM

  /* Its own load address in RAM: else .bss shares .data's program header, whose physical
   * address is .data's copy in FLASH, and a loader that places segments by physical address
   * (QEMU's -kernel) reserves .data + .bss bytes in FLASH from there. */
  .bss (NOLOAD) :
  {
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM AT > RAM

  . = ALIGN(8);
  end = .;
  __end__ = .;
  __StackTop = ORIGIN(RAM) + LENGTH(RAM);
  __stack = __StackTop;
  __eta_stack_reserve = DEFINED(ETA_STACK_RESERVE) ? ETA_STACK_RESERVE : 0;
  __StackLimit = __StackTop - __eta_stack_reserve;
  ASSERT(__bss_end__ <= __StackLimit, "RAM overflow: .data and .bss leave the stack less than ETA_STACK_RESERVE bytes")
}
