# Cross toolchain: Cortex-M4F (hard float, FPv4-SP) with arm-none-eabi-gcc and newlib;
# tests on QEMU's mps2-an386.
set(ETA_MCU m4)
set(ETA_MCU_BOARD mps2_an386)
set(ETA_MCU_PREFIX arm-none-eabi-)
set(ETA_MCU_INSTR_PER_TICK 40)  # benchmarks: SysTick at 25 MHz, 1 GHz of virtual instructions
set(CMAKE_SYSTEM_PROCESSOR arm)
set(ETA_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
include(${CMAKE_CURRENT_LIST_DIR}/mcu-toolchain-common.cmake)
