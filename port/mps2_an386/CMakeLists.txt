# Board support for QEMU's mps2-an386 (Cortex-M4F) and mps2-an500 (Cortex-M7, the same memory
# map): start-up, linker script, the semihosted test-image settings and the heap-free production
# image. The functions below are the board interface every board folder provides.

add_library(eta_mcu_start_semihost OBJECT startup.c)
target_compile_definitions(eta_mcu_start_semihost PRIVATE ETA_START_NEWLIB)
add_library(eta_mcu_start_bare OBJECT startup.c)
add_library(eta_mcu_start_bare_exit OBJECT startup.c)  # the production start-up, reporting main's result
target_compile_definitions(eta_mcu_start_bare_exit PRIVATE ETA_EXIT_SEMIHOSTING)

# Turns an executable into a semihosted QEMU test image (newlib rdimon: heap allowed, for doctest).
function(eta_mcu_semihosted_executable target)
  set(ETA_MCU_LDSCRIPT ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/mps2_an386.ld)
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:eta_mcu_start_semihost>)
  target_compile_definitions(${target} PRIVATE ETA_MCU_INSTR_PER_TICK=${ETA_MCU_INSTR_PER_TICK})
  target_link_options(${target} PRIVATE -T${ETA_MCU_LDSCRIPT} --specs=nano.specs --specs=rdimon.specs
    -Wl,--print-memory-usage)
endfunction()

# Links a production image: nosys, NDEBUG, every allocator entry point wrapped to an undefined
# symbol, so any use of the heap fails the link.
function(eta_mcu_production_executable target)
  cmake_parse_arguments(ARG "EXIT_SEMIHOSTING" "" "" ${ARGN})
  set(ETA_MCU_LDSCRIPT ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/mps2_an386.ld)
  set(ETA_HEAP_WRAP "-Wl,--wrap=malloc,--wrap=_malloc_r,--wrap=calloc,--wrap=_calloc_r,--wrap=realloc,--wrap=_realloc_r,--wrap=free,--wrap=_free_r,--wrap=_sbrk,--wrap=_sbrk_r")
  if(ARG_EXIT_SEMIHOSTING)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:eta_mcu_start_bare_exit>)
  else()
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:eta_mcu_start_bare>)
  endif()
  target_compile_definitions(${target} PRIVATE NDEBUG)
  target_link_options(${target} PRIVATE -T${ETA_MCU_LDSCRIPT} --specs=nano.specs --specs=nosys.specs
    -nostartfiles ${ETA_HEAP_WRAP} -Wl,--print-memory-usage -Wl,-Map=$<TARGET_FILE:${target}>.map)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${ETA_MCU_SIZE} -A -d $<TARGET_FILE:${target}>
    COMMAND ${ETA_MCU_SIZE} $<TARGET_FILE:${target}>
    VERBATIM)
endfunction()
