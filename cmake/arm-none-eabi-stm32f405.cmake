# Cross toolchain: the STM32F405 (Cortex-M4F, the Crazyflie 2.x's MCU) with arm-none-eabi-gcc and
# newlib; the same code-generation flags as cortex-m4f, the board's real memory map (1 MiB flash
# at 0x08000000, 128 KiB SRAM), tests and the firmware-in-the-loop team on QEMU's netduinoplus2.
set(ETA_MCU stm32f405)
set(ETA_MCU_BOARD stm32f405)
set(ETA_MCU_PREFIX arm-none-eabi-)
set(ETA_MCU_INSTR_PER_TICK 125)    # SysTick at 168 MHz: 1 GHz of virtual instructions / 168 MHz = 125/21
set(ETA_MCU_INSTR_PER_TICK_DEN 21)
set(ETA_MCU_SMALL_RAM ON)          # the doctest suite and the benchmarks need more than 128 KiB (cortex-m4f runs them)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(ETA_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
include(${CMAKE_CURRENT_LIST_DIR}/mcu-toolchain-common.cmake)
