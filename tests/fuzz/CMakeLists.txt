# libFuzzer targets (clang, preset `fuzz`): the frame decoder and a planner's receive path, the
# scenario parser, the MPS reader with load and solve. Each ctest runs one target for
# ETA_FUZZ_SECONDS (default 60) from its seed corpus; a finding fails the test. The mutation seed
# is fixed (ETA_FUZZ_SEED, default 1) so that a CI finding replays the same inputs on another
# machine; ETA_FUZZ_SEED=0 lets libFuzzer pick one per run (for long local campaigns).
set(ETA_FUZZ_SECONDS 60 CACHE STRING "seconds per fuzz target in ctest")
set(ETA_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed for the ctest runs (0: random)")
foreach(name frame scenario mps)
  add_executable(eta_fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(eta_fuzz_${name} PRIVATE eta::sim_host)
  target_compile_options(eta_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(eta_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME eta.fuzz.${name}
    COMMAND eta_fuzz_${name} -max_total_time=${ETA_FUZZ_SECONDS} -seed=${ETA_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(eta.fuzz.${name} PROPERTIES TIMEOUT 900)
endforeach()
