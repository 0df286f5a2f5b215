# Board support for QEMU's mps2-an386 (Cortex-M4F) and mps2-an500 (Cortex-M7, the same memory
# map): the shared Arm start-up and board functions (../arm_common) with this linker script.
set(ETA_BOARD_LDSCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
set(ETA_BOARD_DEFINES ETA_BOARD_IRQS=0)
include(${CMAKE_CURRENT_SOURCE_DIR}/../arm_common/board.cmake)
