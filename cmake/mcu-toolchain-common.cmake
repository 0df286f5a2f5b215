# Shared by the MCU toolchain files. The including file sets, before including this one:
#   ETA_MCU         short target name: test names (eta.<ETA_MCU>.*) and scripts/qemu-mcu.sh's target
#   ETA_MCU_BOARD   the board support folder under port/ (start-up, linker script, image functions)
#   ETA_MCU_PREFIX  the GNU toolchain prefix (arm-none-eabi-, riscv64-unknown-elf-)
#   ETA_MCU_FLAGS   the code-generation flags (CPU, ISA, float ABI)
#   ETA_MCU_EXTRA_CXXFLAGS (optional) C++-only compile flags
#   ETA_MCU_LINK_FLAGS (optional) the link's own flags, where the compile flags (which the link
#                   command repeats) must not appear twice; ETA_MCU_FLAGS otherwise
#   ETA_MCU_INSTR_PER_TICK (Arm) instructions per SysTick tick, as a fraction over
#                   ETA_MCU_INSTR_PER_TICK_DEN (optional, default 1)
if(NOT DEFINED ETA_MCU_INSTR_PER_TICK_DEN)
  set(ETA_MCU_INSTR_PER_TICK_DEN 1)
endif()
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_C_COMPILER ${ETA_MCU_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${ETA_MCU_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${ETA_MCU_PREFIX}gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_FLAGS_INIT "${ETA_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${ETA_MCU_FLAGS} ${ETA_MCU_EXTRA_CXXFLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wno-psabi")
if(NOT DEFINED ETA_MCU_LINK_FLAGS)
  set(ETA_MCU_LINK_FLAGS "${ETA_MCU_FLAGS}")
endif()
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ETA_MCU_LINK_FLAGS} -Wl,--gc-sections")

find_program(ETA_MCU_SIZE ${ETA_MCU_PREFIX}size REQUIRED)
find_program(ETA_MCU_NM ${ETA_MCU_PREFIX}nm REQUIRED)

# Eigen and doctest are host-installed header packages.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# ctest runs the cross-built tests under QEMU (semihosting) through this emulator.
set(CMAKE_CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_LIST_DIR}/../scripts/qemu-mcu.sh;${ETA_MCU}")
