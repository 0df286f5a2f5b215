# The board interface of the Arm boards (port/mps2_an386, port/stm32f405). The board's
# CMakeLists sets, then includes this file:
#   ETA_BOARD_LDSCRIPT  its linker script (MEMORY, then INCLUDE sections.ld of this folder)
#   ETA_BOARD_DEFINES   start-up definitions (ETA_BOARD_IRQS, ETA_BOARD_USART1_IRQ)
# and gets the functions every board folder provides: eta_mcu_semihosted_executable (a test
# image: newlib rdimon, heap allowed, for doctest) and eta_mcu_production_executable.
set(ETA_BOARD_LINK_DIR ${CMAKE_CURRENT_LIST_DIR} CACHE INTERNAL "")
set(ETA_BOARD_LDSCRIPT_PATH ${ETA_BOARD_LDSCRIPT} CACHE INTERNAL "")

foreach(variant semihost bare bare_exit)
  add_library(eta_mcu_start_${variant} OBJECT ${CMAKE_CURRENT_LIST_DIR}/startup.c)
  target_compile_definitions(eta_mcu_start_${variant} PRIVATE ${ETA_BOARD_DEFINES})
endforeach()
target_compile_definitions(eta_mcu_start_semihost PRIVATE ETA_START_NEWLIB)
target_compile_definitions(eta_mcu_start_bare_exit PRIVATE ETA_EXIT_SEMIHOSTING)  # the production start-up, reporting main's result

# An image relinks when the board's linker script or sections.ld changes.
function(eta_mcu_link_depends target)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${ETA_BOARD_LDSCRIPT_PATH} ${ETA_BOARD_LINK_DIR}/sections.ld)
endfunction()

function(eta_mcu_semihosted_executable target)
  eta_mcu_link_depends(${target})
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:eta_mcu_start_semihost>)
  target_compile_definitions(${target} PRIVATE ETA_MCU_INSTR_PER_TICK=${ETA_MCU_INSTR_PER_TICK}
    ETA_MCU_INSTR_PER_TICK_DEN=${ETA_MCU_INSTR_PER_TICK_DEN})
  target_link_options(${target} PRIVATE -L${ETA_BOARD_LINK_DIR} -T${ETA_BOARD_LDSCRIPT_PATH} --specs=nano.specs
    --specs=rdimon.specs -Wl,--print-memory-usage)
endfunction()

# Links a production image: nosys, NDEBUG, every allocator entry point wrapped to an undefined
# symbol, so any use of the heap fails the link.
function(eta_mcu_production_executable target)
  cmake_parse_arguments(ARG "EXIT_SEMIHOSTING" "" "" ${ARGN})
  eta_mcu_link_depends(${target})
  set(ETA_HEAP_WRAP "-Wl,--wrap=malloc,--wrap=_malloc_r,--wrap=calloc,--wrap=_calloc_r,--wrap=realloc,--wrap=_realloc_r,--wrap=free,--wrap=_free_r,--wrap=_sbrk,--wrap=_sbrk_r")
  if(ARG_EXIT_SEMIHOSTING)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:eta_mcu_start_bare_exit>)
  else()
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:eta_mcu_start_bare>)
  endif()
  target_compile_definitions(${target} PRIVATE NDEBUG)
  target_link_options(${target} PRIVATE -L${ETA_BOARD_LINK_DIR} -T${ETA_BOARD_LDSCRIPT_PATH} --specs=nano.specs
    --specs=nosys.specs -nostartfiles ${ETA_HEAP_WRAP} -Wl,--print-memory-usage -Wl,-Map=$<TARGET_FILE:${target}>.map)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${ETA_MCU_SIZE} -A -d $<TARGET_FILE:${target}>
    COMMAND ${ETA_MCU_SIZE} $<TARGET_FILE:${target}>
    VERBATIM)
endfunction()
