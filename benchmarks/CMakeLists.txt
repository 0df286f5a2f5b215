# Host benchmarks: they report numbers; they never pass or fail on a threshold.
add_executable(eta_bench_milp bench_milp.cpp)
target_link_libraries(eta_bench_milp PRIVATE eta::sim_host)
target_compile_definitions(eta_bench_milp PRIVATE ETA_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
eta_strict_warnings(eta_bench_milp)

add_executable(eta_bench bench.cpp)
target_link_libraries(eta_bench PRIVATE eta::sim_host)
target_compile_definitions(eta_bench PRIVATE ETA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
eta_strict_warnings(eta_bench)
