# Board support for QEMU's RISC-V virt machine (RV32): DRAM at 0x80000000, where QEMU starts a
# -kernel image without firmware (-bios none). picolibc's linker script and crt0 place the image:
# 4 MiB of code at 0x80000000, 8 MiB of data above it, the stack at the top of the data.

# Turns an executable into a semihosted QEMU test image (picolibc semihost crt0: argv, exit code).
function(eta_mcu_semihosted_executable target)
  target_link_options(${target} PRIVATE -Wl,--defsym=__flash=0x80000000 -Wl,--defsym=__flash_size=0x400000
    -Wl,--defsym=__ram=0x80400000 -Wl,--defsym=__ram_size=0x800000 -Wl,--defsym=__stack_size=0x10000
    --crt0=semihost --oslib=semihost -Wl,--print-memory-usage)
endfunction()

# Links a production image: picolibc's minimal crt0 and no OS library, NDEBUG, every allocator
# entry point wrapped to an undefined symbol, so any use of the heap fails the link.
# EXIT_SEMIHOSTING: picolibc's semihost crt0 instead, reporting main's result (check builds only).
function(eta_mcu_production_executable target)
  cmake_parse_arguments(ARG "EXIT_SEMIHOSTING" "" "" ${ARGN})
  set(heap_wrap "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=sbrk,--wrap=_sbrk,--wrap=aligned_alloc,--wrap=memalign,--wrap=posix_memalign")
  if(ARG_EXIT_SEMIHOSTING)
    set(crt --crt0=semihost --oslib=semihost)
  else()
    set(crt --crt0=minimal)
  endif()
  target_compile_definitions(${target} PRIVATE NDEBUG)
  target_link_options(${target} PRIVATE -Wl,--defsym=__flash=0x80000000 -Wl,--defsym=__flash_size=0x400000
    -Wl,--defsym=__ram=0x80400000 -Wl,--defsym=__ram_size=0x800000 -Wl,--defsym=__stack_size=0x4000
    ${crt} ${heap_wrap} -Wl,--print-memory-usage -Wl,-Map=$<TARGET_FILE:${target}>.map)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${ETA_MCU_SIZE} -A -d $<TARGET_FILE:${target}>
    COMMAND ${ETA_MCU_SIZE} $<TARGET_FILE:${target}>
    VERBATIM)
endfunction()
