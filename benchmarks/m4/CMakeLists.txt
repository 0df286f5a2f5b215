# The Cortex-M4 benchmark image (semihosted). Run it with scripts/qemu-m4-icount.sh; see README.
add_executable(eta_m4_bench bench_m4.cpp)
target_include_directories(eta_m4_bench PRIVATE ${CMAKE_SOURCE_DIR}/sim_host/include)
target_link_libraries(eta_m4_bench PRIVATE eta::core)
target_compile_options(eta_m4_bench PRIVATE -Wno-psabi)
eta_m4_semihosted_executable(eta_m4_bench)
target_link_options(eta_m4_bench PRIVATE -u _printf_float)  # newlib-nano prints floats only on request

# The planner replaying the paper scenario's recorded planning calls (benchmarks/m4/paper_calls.inc,
# `make record-m4` regenerates it): instructions per call, and a bit-identity check against the host.
add_executable(eta_m4_bench_planner bench_planner.cpp)
target_link_libraries(eta_m4_bench_planner PRIVATE eta::core)
target_compile_options(eta_m4_bench_planner PRIVATE -Wno-psabi)
eta_m4_semihosted_executable(eta_m4_bench_planner)
add_test(NAME eta.m4.planner_replay_matches_host
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/qemu-m4-icount.sh $<TARGET_FILE:eta_m4_bench_planner>)
set_tests_properties(eta.m4.planner_replay_matches_host PROPERTIES TIMEOUT 600
  PASS_REGULAR_EXPRESSION "mismatches 0")
