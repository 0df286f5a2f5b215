# The Cortex-M4 benchmark image (semihosted). Run it with cmake/qemu-m4-icount.sh; see README.
add_executable(eta_m4_bench bench_m4.cpp)
target_include_directories(eta_m4_bench PRIVATE ${CMAKE_SOURCE_DIR}/sim_host/include)
target_link_libraries(eta_m4_bench PRIVATE eta::core)
target_compile_options(eta_m4_bench PRIVATE -Wno-psabi)
eta_m4_semihosted_executable(eta_m4_bench)
target_link_options(eta_m4_bench PRIVATE -u _printf_float)  # newlib-nano prints floats only on request
