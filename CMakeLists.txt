cmake_minimum_required(VERSION 3.25)
project(eta VERSION 0.1.0 DESCRIPTION "Emergent task allocation for mobile robots" LANGUAGES C CXX)

include(CMakeDependentOption)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ETA_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
cmake_dependent_option(ETA_BUILD_BENCHMARKS "Build the host benchmarks" ON
  "PROJECT_IS_TOP_LEVEL;NOT CMAKE_CROSSCOMPILING" OFF)
cmake_dependent_option(ETA_BUILD_SIM "Build the host simulator and tools" ON
  "NOT CMAKE_CROSSCOMPILING" OFF)
option(ETA_WERROR "Treat warnings of eta's own targets as errors" OFF)
option(ETA_SANITIZE "Build everything with ASan+UBSan (host only)" OFF)
set(ETA_CONFIG_DEFINES "" CACHE STRING "Capacity overrides, e.g. ETA_MILP_MAX_ROWS=96;ETA_SCALAR_DOUBLE=1")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EtaTargetOptions)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(ETA_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
add_subdirectory(port)
if(ETA_BUILD_SIM)
  add_subdirectory(sim_host)
endif()
if(ETA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ETA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(benchmarks/m4)
endif()
