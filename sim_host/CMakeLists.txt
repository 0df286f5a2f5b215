# Host-only code: the simulator and tools. The standard library is allowed here.
add_library(eta_sim_host STATIC src/milp_io.cpp)
add_library(eta::sim_host ALIAS eta_sim_host)
target_include_directories(eta_sim_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(eta_sim_host PUBLIC eta::core eta::port_api)
eta_strict_warnings(eta_sim_host)

add_executable(eta_milp tools/eta_milp.cpp)
target_link_libraries(eta_milp PRIVATE eta::sim_host)
eta_strict_warnings(eta_milp)
