# Host benchmarks: they report numbers; they never pass or fail on a threshold.
add_executable(eta_bench_milp bench_milp.cpp)
target_link_libraries(eta_bench_milp PRIVATE eta::sim_host)
target_compile_definitions(eta_bench_milp PRIVATE ETA_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data/public")
eta_strict_warnings(eta_bench_milp)

add_executable(eta_bench bench.cpp)
target_link_libraries(eta_bench PRIVATE eta::sim_host)
eta_strict_warnings(eta_bench)

# The MCU planner replay (benchmarks/mcu/bench_planner.cpp) on the host: wall ns per call, for
# profilers (`valgrind --tool=callgrind build/host-release/bin/eta_bench_planner_replay`). With the
# default configuration (float, config.hpp's capacities: what `make record-m4` recorded) each
# must reproduce the recorded outputs bit for bit, as the M4 image does.
# eta_bench_planner_replay_new_ground replays the paper run planned with new_ground_settings().
set(_replay_suffixes _new_ground)
foreach(rung IN LISTS ETA_CAPACITY_RUNGS)
  eta_rung_suffix(${rung} suffix)
  list(APPEND _replay_suffixes "${suffix}")
endforeach()
foreach(suffix IN LISTS _replay_suffixes)
  add_executable(eta_bench_planner_replay${suffix} mcu/bench_planner.cpp)
  target_link_libraries(eta_bench_planner_replay${suffix} PRIVATE eta::core)
  target_compile_definitions(eta_bench_planner_replay${suffix} PRIVATE ETA_REPLAY_CALLS="paper_calls${suffix}.inc")
  eta_strict_warnings(eta_bench_planner_replay${suffix})
  if(ETA_CONFIG_DEFINES STREQUAL "")
    add_test(NAME eta.bench.host_planner_replay${suffix}_matches_recording COMMAND eta_bench_planner_replay${suffix})
    set_tests_properties(eta.bench.host_planner_replay${suffix}_matches_recording PROPERTIES PASS_REGULAR_EXPRESSION "mismatches 0")
  endif()
endforeach()
