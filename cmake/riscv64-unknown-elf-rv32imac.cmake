# Cross toolchain: RV32IMAC (no FPU: float and double in software) with riscv64-unknown-elf-gcc
# and picolibc; tests on QEMU's virt machine (semihosting).
#
# Debian ships no C++ standard library for riscv64-unknown-elf. eta's lib/ and port/ need only
# header-only parts of it (<cstdint>, <cstddef>, <type_traits>, <limits>; the tests also <cmath>,
# <cstring>, <algorithm>), so the C++ headers come from the bare-metal newlib build of the same
# GCC 12 libstdc++ (Debian's libstdc++-arm-none-eabi-newlib, whose configuration is for newlib,
# which picolibc descends from), and executables link with the C driver: nothing of the C++
# library is linked. The unit tests run on doctest_lite (tests/support/doctest_lite).
set(ETA_MCU rv32)
set(ETA_MCU_BOARD riscv_virt)
set(ETA_MCU_PREFIX riscv64-unknown-elf-)
set(CMAKE_SYSTEM_PROCESSOR riscv32)
set(ETA_MCU_FLAGS "-march=rv32imac -mabi=ilp32 --specs=picolibc.specs")
set(ETA_MCU_LINK_FLAGS "")  # the link command repeats the compile flags (picolibc.specs once only)

file(GLOB ETA_RV32_CXX_INCLUDE LIST_DIRECTORIES true /usr/include/newlib/c++/12*)
list(SORT ETA_RV32_CXX_INCLUDE)
list(GET ETA_RV32_CXX_INCLUDE -1 ETA_RV32_CXX_INCLUDE)
if(NOT EXISTS ${ETA_RV32_CXX_INCLUDE}/type_traits OR NOT EXISTS ${ETA_RV32_CXX_INCLUDE}/arm-none-eabi/bits/c++config.h)
  message(FATAL_ERROR "eta rv32imac: the GCC 12 C++ headers of libstdc++-arm-none-eabi-newlib are missing "
                      "(apt-get install libstdc++-arm-none-eabi-newlib)")
endif()
set(ETA_MCU_EXTRA_CXXFLAGS "-isystem ${ETA_RV32_CXX_INCLUDE} -isystem ${ETA_RV32_CXX_INCLUDE}/arm-none-eabi")
include(${CMAKE_CURRENT_LIST_DIR}/mcu-toolchain-common.cmake)
set(CMAKE_CXX_LINK_EXECUTABLE "<CMAKE_C_COMPILER> <FLAGS> <CMAKE_CXX_LINK_FLAGS> <LINK_FLAGS> <OBJECTS> -o <TARGET> <LINK_LIBRARIES>")
