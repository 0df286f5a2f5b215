# Cross toolchain: Cortex-M7 with the double-precision FPU (FPv5-D16, hard float) with
# arm-none-eabi-gcc and newlib; tests on QEMU's mps2-an500 (the mps2-an386 memory map).
set(ETA_MCU m7)
set(ETA_MCU_BOARD mps2_an386)
set(ETA_MCU_PREFIX arm-none-eabi-)
set(ETA_MCU_INSTR_PER_TICK 40)  # benchmarks: SysTick at 25 MHz, 1 GHz of virtual instructions
set(CMAKE_SYSTEM_PROCESSOR arm)
set(ETA_MCU_FLAGS "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16")
include(${CMAKE_CURRENT_LIST_DIR}/mcu-toolchain-common.cmake)
