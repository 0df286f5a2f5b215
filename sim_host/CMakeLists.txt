# Host-only code: the simulator and tools. The standard library is allowed here.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(CBC IMPORTED_TARGET cbc)
endif()

# The built-in paper scenario is the shipped file, embedded as a raw string literal.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.scn ETA_PAPER_SCENARIO)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_scenario.inc
     CONTENT "R\"eta_scn(${ETA_PAPER_SCENARIO})eta_scn\"\n" @ONLY)
add_library(eta_sim_host STATIC src/milp_io.cpp src/cbc_bridge.cpp src/scenario.cpp src/medium.cpp src/simulator.cpp src/report.cpp)
target_include_directories(eta_sim_host PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.scn)
add_library(eta::sim_host ALIAS eta_sim_host)
target_include_directories(eta_sim_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(eta_sim_host PUBLIC eta::core eta::port_api)
if(CBC_FOUND)
  target_link_libraries(eta_sim_host PRIVATE PkgConfig::CBC)
  target_compile_definitions(eta_sim_host PRIVATE ETA_HAVE_CBC=1)
  message(STATUS "eta: CBC ${CBC_VERSION} found: cross-checks and benchmarks against CBC enabled")
else()
  message(STATUS "eta: CBC not found: CBC cross-checks report that CBC is missing")
endif()
set(ETA_HAVE_CBC ${CBC_FOUND} PARENT_SCOPE)
eta_strict_warnings(eta_sim_host)

add_executable(eta_milp tools/eta_milp.cpp)
target_link_libraries(eta_milp PRIVATE eta::sim_host)
eta_strict_warnings(eta_milp)

add_executable(eta_sim tools/eta_sim.cpp)
target_link_libraries(eta_sim PRIVATE eta::sim_host)
eta_strict_warnings(eta_sim)
