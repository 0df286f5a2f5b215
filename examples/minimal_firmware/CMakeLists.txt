# A firmware project consuming eta. Three ways to get the library:
#   installed package:  cmake -S . -B build -DCMAKE_PREFIX_PATH=<eta's install prefix>
#   eta's source tree:  cmake -S . -B build -DETA_SOURCE_DIR=<eta's checkout>      (add_subdirectory)
#   FetchContent:       cmake -S . -B build -DETA_FETCH=ON -DETA_GIT_REPOSITORY=<url> [-DETA_GIT_TAG=main]
# A cross build passes eta's (or its own) toolchain file: -DCMAKE_TOOLCHAIN_FILE=.../arm-none-eabi-cortex-m4f.cmake
cmake_minimum_required(VERSION 3.25)
project(eta_minimal_firmware LANGUAGES C CXX)

set(ETA_SOURCE_DIR "" CACHE PATH "eta's source tree, used through add_subdirectory")
option(ETA_FETCH "Get eta with FetchContent" OFF)
if(ETA_SOURCE_DIR)
  add_subdirectory(${ETA_SOURCE_DIR} eta EXCLUDE_FROM_ALL)
elseif(ETA_FETCH)
  include(FetchContent)
  set(ETA_GIT_TAG main CACHE STRING "eta's git tag or branch")
  FetchContent_Declare(eta GIT_REPOSITORY ${ETA_GIT_REPOSITORY} GIT_TAG ${ETA_GIT_TAG})
  FetchContent_MakeAvailable(eta)
else()
  find_package(eta 0.5 REQUIRED)
endif()

add_executable(minimal_firmware main.cpp)
target_link_libraries(minimal_firmware PRIVATE eta::core eta::port_null)
set_target_properties(minimal_firmware PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
if(CMAKE_CROSSCOMPILING)
  # No board support here: newlib's nosys stubs, so the image links (heap-free is eta's own check).
  target_link_options(minimal_firmware PRIVATE --specs=nano.specs --specs=nosys.specs)
endif()
