# The MCU solver benchmark image (semihosted). Run it with scripts/qemu-mcu-icount.sh; see docs/benchmarks.md.
add_executable(eta_mcu_bench bench_solver.cpp)
target_include_directories(eta_mcu_bench PRIVATE ${CMAKE_SOURCE_DIR}/sim_host/include)
target_link_libraries(eta_mcu_bench PRIVATE eta::core)
target_compile_options(eta_mcu_bench PRIVATE -Wno-psabi)
eta_mcu_semihosted_executable(eta_mcu_bench)
target_link_options(eta_mcu_bench PRIVATE -u _printf_float)  # newlib-nano prints floats only on request

# The planner replaying the paper scenario's recorded planning calls, one image per capacity rung
# and one of the paper run planned with new_ground_settings() on Planner<NewGroundConfig>
# (benchmarks/mcu/paper_calls*.inc, `make record-m4` regenerates them): instructions per call, and
# a bit-identity check against the host.
# The recordings are of the default configuration (float, config.hpp's capacities): other
# configurations (the cortex-m7-double preset) run the replays as benchmarks only.
function(eta_replay_image suffix)  # eta_mcu_bench_planner<suffix> replays paper_calls<suffix>.inc
  add_executable(eta_mcu_bench_planner${suffix} bench_planner.cpp)
  target_link_libraries(eta_mcu_bench_planner${suffix} PRIVATE eta::core)
  target_compile_definitions(eta_mcu_bench_planner${suffix} PRIVATE ETA_REPLAY_CALLS="paper_calls${suffix}.inc")
  target_compile_options(eta_mcu_bench_planner${suffix} PRIVATE -Wno-psabi)
  eta_mcu_semihosted_executable(eta_mcu_bench_planner${suffix})
  if(ETA_CONFIG_DEFINES STREQUAL "")
    add_test(NAME eta.${ETA_MCU}.planner_replay${suffix}_matches_host
      COMMAND ${CMAKE_SOURCE_DIR}/scripts/qemu-mcu-icount.sh ${ETA_MCU} $<TARGET_FILE:eta_mcu_bench_planner${suffix}>)
    set_tests_properties(eta.${ETA_MCU}.planner_replay${suffix}_matches_host PROPERTIES TIMEOUT 600
      PASS_REGULAR_EXPRESSION "mismatches 0")
  endif()
endfunction()
foreach(rung IN LISTS ETA_CAPACITY_RUNGS)
  eta_rung_suffix(${rung} suffix)
  eta_replay_image("${suffix}")
endforeach()
eta_replay_image(_new_ground)
