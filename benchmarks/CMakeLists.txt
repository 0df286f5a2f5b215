add_executable(eta_bench_milp bench_milp.cpp)
