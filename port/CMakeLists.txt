add_library(eta_port_api INTERFACE)
add_library(eta::port_api ALIAS eta_port_api)
target_include_directories(eta_port_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(eta_port_api INTERFACE eta::core)
set_target_properties(eta_port_api PROPERTIES EXPORT_NAME port_api)

add_library(eta_port_null STATIC null/null_port.cpp)
add_library(eta::port_null ALIAS eta_port_null)
target_link_libraries(eta_port_null PUBLIC eta::port_api)
eta_embedded_profile(eta_port_null)
set_target_properties(eta_port_null PROPERTIES EXPORT_NAME port_null)

# A radio port over a byte stream (a UART): COBS packets with a CRC (eta/port/serial_link.hpp).
add_library(eta_port_serial STATIC serial/serial_link.cpp)
add_library(eta::port_serial ALIAS eta_port_serial)
target_link_libraries(eta_port_serial PUBLIC eta::port_api)
eta_embedded_profile(eta_port_serial)
set_target_properties(eta_port_serial PROPERTIES EXPORT_NAME port_serial)

if(CMAKE_CROSSCOMPILING AND ETA_MCU_BOARD AND PROJECT_IS_TOP_LEVEL)
  add_subdirectory(${ETA_MCU_BOARD})  # the board: eta_mcu_semihosted_executable, eta_mcu_production_executable
  add_subdirectory(mcu_images)
endif()

# Host network ports (POSIX hosts only).
if(NOT CMAKE_CROSSCOMPILING AND UNIX)
  add_library(eta_port_posix_udp STATIC posix_udp/posix_udp.cpp)
  add_library(eta::port_posix_udp ALIAS eta_port_posix_udp)
  target_link_libraries(eta_port_posix_udp PUBLIC eta::port_api)
  eta_embedded_profile(eta_port_posix_udp)
  set_target_properties(eta_port_posix_udp PROPERTIES EXPORT_NAME port_posix_udp)

  # Cyclone DDS: optional; built when the package (cyclonedds-dev, idlc from cyclonedds-tools)
  # is present. ETA_REQUIRE_CYCLONEDDS=ON makes its absence an error (CI installs it).
  # The loopback-only Cyclone DDS configuration of eta_team and the tests.
  set(ETA_CYCLONEDDS_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds/loopback.xml PARENT_SCOPE)
  option(ETA_REQUIRE_CYCLONEDDS "Fail the configure step when Cyclone DDS is missing" OFF)
  find_package(CycloneDDS QUIET)
  find_program(ETA_IDLC idlc)
  if(CycloneDDS_FOUND AND ETA_IDLC)
    add_library(eta_port_cyclonedds STATIC cyclonedds/cyclonedds_port.cpp)
    add_library(eta::port_cyclonedds ALIAS eta_port_cyclonedds)
    idlc_generate(TARGET eta_dds_frame FILES cyclonedds/eta_frame.idl DEFAULT_EXTENSIBILITY final)
    target_link_libraries(eta_port_cyclonedds PUBLIC eta::port_api PRIVATE eta_dds_frame CycloneDDS::ddsc)
    eta_embedded_profile(eta_port_cyclonedds)
    set(ETA_HAVE_CYCLONEDDS ON PARENT_SCOPE)
    message(STATUS "eta: Cyclone DDS ${CycloneDDS_VERSION} found: the DDS port, its tests and eta_node --port dds are built")
  elseif(ETA_REQUIRE_CYCLONEDDS)
    message(FATAL_ERROR "eta: Cyclone DDS not found (apt-get install cyclonedds-dev cyclonedds-tools)")
  else()
    set(ETA_HAVE_CYCLONEDDS OFF PARENT_SCOPE)
    message(STATUS "eta: Cyclone DDS not found: the DDS port is not built")
  endif()
endif()
