add_library(eta_core STATIC
  src/assert.cpp
  src/status.cpp
  src/milp/basis_factor.cpp
  src/milp/lp_engine.cpp
  src/milp/search.cpp
  src/milp/tree.cpp
  src/milp/branching.cpp
  src/milp/node_heuristics.cpp
  src/milp/domain.cpp
  src/milp/pump.cpp
  src/milp/strong_branching.cpp
  src/milp/extended_search.cpp
  src/model/world.cpp
  src/model/explored.cpp
  src/model/frontier.cpp
  src/model/geometry.cpp
  src/model/evaluator.cpp
  src/model/linearize.cpp
  src/model/formulation.cpp
  src/model/position_search.cpp
  src/model/heuristic.cpp
  src/model/cgo.cpp
  src/wire/auth.cpp
  src/wire/codec.cpp
  src/planner/knowledge.cpp
  src/planner/intake.cpp
  src/planner/local_problem.cpp
  src/planner/exchange.cpp
)
add_library(eta::core ALIAS eta_core)
# lib/include only: the radio/clock contract the planner calls is the caller's, so it lives here
# (eta/port/radio.hpp); the ports' own headers (port/include) are not visible to lib/.
target_include_directories(eta_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(eta_core PUBLIC cxx_std_17)
# The capacities are part of the ABI: a consumer compiles with the same ones (exported).
target_compile_definitions(eta_core PUBLIC ${ETA_CONFIG_DEFINES})
# No fused multiply-add in code that instantiates eta's templates either: the same bits everywhere.
target_compile_options(eta_core INTERFACE -ffp-contract=off)
set_target_properties(eta_core PROPERTIES EXPORT_NAME core)
if(ETA_SANITIZE AND NOT CMAKE_CROSSCOMPILING)  # an instrumented library needs the sanitizer runtimes
  target_link_options(eta_core INTERFACE -fsanitize=address,undefined)
endif()
# Eigen: nothing in the library needs linear algebra beyond 2-D points (lib/model/geometry.hpp),
# so eta_core does not link it. eta::eigen is eta's Eigen configuration (fixed-size only, no
# malloc, eigen_assert routed to ETA_ASSERT: eta/detail/eigen.hpp) for code that wants it.
if(TARGET Eigen3::Eigen)
  add_library(eta_eigen INTERFACE)
  add_library(eta::eigen ALIAS eta_eigen)
  target_link_libraries(eta_eigen INTERFACE eta_core Eigen3::Eigen)
  set_target_properties(eta_eigen PROPERTIES EXPORT_NAME eigen)
endif()
eta_embedded_profile(eta_core)
