# The MCU solver benchmark image (semihosted). Run it with scripts/qemu-mcu-icount.sh; see README.
add_executable(eta_mcu_bench bench_solver.cpp)
target_include_directories(eta_mcu_bench PRIVATE ${CMAKE_SOURCE_DIR}/sim_host/include)
target_link_libraries(eta_mcu_bench PRIVATE eta::core)
target_compile_options(eta_mcu_bench PRIVATE -Wno-psabi)
eta_mcu_semihosted_executable(eta_mcu_bench)
target_link_options(eta_mcu_bench PRIVATE -u _printf_float)  # newlib-nano prints floats only on request

# The planner replaying the paper scenario's recorded planning calls (benchmarks/mcu/paper_calls.inc,
# `make record-m4` regenerates it): instructions per call, and a bit-identity check against the host.
add_executable(eta_mcu_bench_planner bench_planner.cpp)
target_link_libraries(eta_mcu_bench_planner PRIVATE eta::core)
target_compile_options(eta_mcu_bench_planner PRIVATE -Wno-psabi)
eta_mcu_semihosted_executable(eta_mcu_bench_planner)
# The recording is of the default configuration (float, DefaultConfig): other configurations
# (the cortex-m7-double preset) run the replay as a benchmark only.
if(ETA_CONFIG_DEFINES STREQUAL "")
  add_test(NAME eta.${ETA_MCU}.planner_replay_matches_host
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/qemu-mcu-icount.sh ${ETA_MCU} $<TARGET_FILE:eta_mcu_bench_planner>)
  set_tests_properties(eta.${ETA_MCU}.planner_replay_matches_host PROPERTIES TIMEOUT 600
    PASS_REGULAR_EXPRESSION "mismatches 0")
endif()
