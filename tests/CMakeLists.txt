# Unit tests (doctest). The same sources run on the host and on the emulated Cortex-M4;
# tests that read files or call CBC are host-only.
set(ETA_UNIT_TESTS
  support/test_main.cpp
  support/planner_fixture.cpp
  lib/test_containers.cpp
  lib/test_eigen.cpp
  lib/milp/test_solver_small.cpp
  lib/milp/test_solver_random.cpp
  lib/milp/test_basis_factor.cpp
  lib/model/test_world.cpp
  lib/model/test_geometry.cpp
  lib/model/test_evaluator.cpp
  lib/model/test_frontier.cpp
  lib/model/test_linearize.cpp
  lib/model/test_formulation.cpp
  lib/model/test_cgo.cpp
  lib/wire/test_codec.cpp
  lib/wire/test_auth.cpp
  lib/planner/test_planner.cpp
  lib/planner/test_overflow.cpp
  port/test_null_port.cpp
  port/test_serial_port.cpp
)

# A board with little RAM (ETA_MCU_SMALL_RAM: the stm32f405's 128 KiB) runs its images and the
# firmware-in-the-loop team only; the doctest suite and the digest run on the same core with the
# same code flags in the cortex-m4f preset.
if(ETA_MCU_SMALL_RAM)
  add_library(eta_tests INTERFACE)  # nothing to build; the image checks below still run
else()
add_executable(eta_tests ${ETA_UNIT_TESTS})
target_link_libraries(eta_tests PRIVATE eta::core eta::eigen eta::port_null eta::port_serial)
target_compile_definitions(eta_tests PRIVATE ETA_TEST_PROFILE=1)
eta_strict_warnings(eta_tests)

if(NOT CMAKE_CROSSCOMPILING)
  find_package(doctest REQUIRED)
  include(doctest)
  target_sources(eta_tests PRIVATE support/alloc_guard.cpp
    sim_host/test_milp_io.cpp sim_host/test_public_instances.cpp sim_host/test_cbc_crosscheck.cpp
    sim_host/test_sim.cpp sim_host/test_bad_inputs.cpp sim_host/test_team.cpp)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(eta_tests PRIVATE doctest::doctest eta::sim_host nlohmann_json::nlohmann_json)
  target_link_options(eta_tests PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
  target_compile_definitions(eta_tests PRIVATE
    ETA_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data/public" ETA_TOOL_DIR="$<TARGET_FILE_DIR:eta_milp>"
    ETA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" ETA_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim_host/scenarios")
  add_executable(eta_digest determinism/digest.cpp)
  target_link_libraries(eta_digest PRIVATE eta::sim_host)
  eta_strict_warnings(eta_digest)
  doctest_discover_tests(eta_tests TEST_PREFIX "eta." PROPERTIES TIMEOUT 600
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
elseif(NOT ETA_MCU_SMALL_RAM)
  if(ETA_MCU STREQUAL "rv32")
    # No C++ library to link on this target: doctest_lite, doctest's API subset, header-only.
    target_include_directories(eta_tests SYSTEM PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/doctest_lite)
  else()
    # doctest is a host header package: expose only its own folder to the cross compiler.
    set(ETA_DOCTEST_INCLUDE ${CMAKE_BINARY_DIR}/doctest_include)
    file(MAKE_DIRECTORY ${ETA_DOCTEST_INCLUDE})
    find_path(ETA_DOCTEST_DIR doctest/doctest.h PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
    file(CREATE_LINK ${ETA_DOCTEST_DIR}/doctest ${ETA_DOCTEST_INCLUDE}/doctest SYMBOLIC)
    target_include_directories(eta_tests SYSTEM PRIVATE ${ETA_DOCTEST_INCLUDE})
    # The Arm test image (only) uses exceptions, for doctest's REQUIRE; lib/ stays -fno-exceptions.
    target_compile_options(eta_tests PRIVATE -fexceptions)
  endif()
  target_sources(eta_tests PRIVATE support/no_alloc_guard.cpp)
  target_include_directories(eta_tests PRIVATE ${CMAKE_SOURCE_DIR}/sim_host/include)  # header-only, heap-free parts
  target_compile_definitions(eta_tests PRIVATE DOCTEST_CONFIG_NO_POSIX_SIGNALS DOCTEST_CONFIG_NO_MULTITHREADING)
  target_compile_options(eta_tests PRIVATE -Wno-psabi)
  eta_mcu_semihosted_executable(eta_tests)
  # Runs under QEMU through CMAKE_CROSSCOMPILING_EMULATOR.
  add_test(NAME eta.${ETA_MCU}.unit_tests COMMAND eta_tests)  # no --duration: no usable clock here
  # qemu-mcu.sh's own limit (600 s by default) just under ctest's: the double build (software
  # double on the M7's single-precision FPU) runs the suite in most of it.
  set_tests_properties(eta.${ETA_MCU}.unit_tests PROPERTIES TIMEOUT 900 ENVIRONMENT "ETA_QEMU_TIMEOUT=870")

  # The host/target determinism check (make test-determinism compares with eta_digest).
  add_executable(eta_mcu_digest determinism/digest.cpp)
  target_include_directories(eta_mcu_digest PRIVATE ${CMAKE_SOURCE_DIR}/sim_host/include)
  target_link_libraries(eta_mcu_digest PRIVATE eta::core)
  target_compile_options(eta_mcu_digest PRIVATE -Wno-psabi)
  eta_mcu_semihosted_executable(eta_mcu_digest)
endif()
endif()  # ETA_MCU_SMALL_RAM

if(CMAKE_CROSSCOMPILING)

  # The link-time heap proof: the production image links (it is part of `all`), and an image
  # that calls malloc does not.
  add_test(NAME eta.${ETA_MCU}.production_image_has_no_allocator
    COMMAND ${CMAKE_COMMAND} -DNM=${ETA_MCU_NM} -DIMAGE=$<TARGET_FILE:eta_mcu_image>
            -P ${CMAKE_SOURCE_DIR}/cmake/check_no_heap_symbols.cmake)
  # The production image's start-up (static constructors, then main) runs one planner period on
  # the null port to a plan: exit 0 (a start-up that skipped the static constructors would leave
  # the planner's views null, and the image would fault in plan()).
  foreach(rung IN LISTS ETA_CAPACITY_RUNGS)  # one production image per capacity rung
    eta_rung_suffix(${rung} suffix)
    add_test(NAME eta.${ETA_MCU}.production_image${suffix}_runs_a_period
      COMMAND ${CMAKE_COMMAND} -E env ETA_QEMU_TIMEOUT=120 ${CMAKE_SOURCE_DIR}/scripts/qemu-mcu.sh ${ETA_MCU} $<TARGET_FILE:eta_mcu_image${suffix}_check>)
  endforeach()
  # SmallConfig's promise, in the default configuration (float, config.hpp's capacities): the
  # small image's RAM (data + bss) leaves a 64 KiB-SRAM part at least 24 KiB for the
  # application's own data and the stack. (A double-scalar planner holds twice the bytes.)
  if(ETA_CONFIG_DEFINES STREQUAL "")
    add_test(NAME eta.${ETA_MCU}.small_image_fits_64k_sram_with_24k_to_spare
      COMMAND ${CMAKE_COMMAND} -DSIZE=${ETA_MCU_SIZE} -DIMAGE=$<TARGET_FILE:eta_mcu_image_small> -DMAX_DATA=256 -DMAX_RAM=40960
              -P ${CMAKE_SOURCE_DIR}/cmake/check_image_data.cmake)
  endif()
  add_test(NAME eta.${ETA_MCU}.static_planner_is_bss
    COMMAND ${CMAKE_COMMAND} -DSIZE=${ETA_MCU_SIZE} -DIMAGE=$<TARGET_FILE:eta_mcu_image> -DMAX_DATA=256
            -P ${CMAKE_SOURCE_DIR}/cmake/check_image_data.cmake)
  add_test(NAME eta.${ETA_MCU}.whole_library_has_no_allocator
    COMMAND ${CMAKE_COMMAND} -DNM=${ETA_MCU_NM} -DIMAGE=$<TARGET_FILE:eta_mcu_whole_library>
            -P ${CMAKE_SOURCE_DIR}/cmake/check_no_heap_symbols.cmake)
  # Worst-case stack of the solver and the model's entry points from -fcallgraph-info=su; fails
  # on recursion or dynamic frames.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  # One .ci file per source of eta_core (its SOURCES, the one list).
  get_target_property(eta_core_sources eta_core SOURCES)
  set(eta_core_callgraphs "")
  foreach(src IN LISTS eta_core_sources)
    list(APPEND eta_core_callgraphs ${CMAKE_BINARY_DIR}/lib/CMakeFiles/eta_core.dir/${src}.ci)
  endforeach()
  add_test(NAME eta.${ETA_MCU}.stack_depth_bounded
    COMMAND ${CMAKE_COMMAND} -E env ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/stack_depth.py
            library ${eta_core_callgraphs})
  # The published figures of this target (docs/results/<preset>.json: image sizes, stack, replay
  # instructions per capacity rung) are what this build measures.
  get_filename_component(eta_build_name ${CMAKE_BINARY_DIR} NAME)
  if(eta_build_name MATCHES "^(cortex-m4f|cortex-m7|rv32imac)$")
    add_test(NAME eta.${ETA_MCU}.documented_results_match_this_build
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/results.py check-build ${eta_build_name} ${CMAKE_BINARY_DIR})
    set_tests_properties(eta.${ETA_MCU}.documented_results_match_this_build PROPERTIES TIMEOUT 900)
  endif()
  # A firmware project consuming the installed cross build (examples/minimal_firmware).
  if(ETA_MCU STREQUAL "m4")
    add_test(NAME eta.package.cortex_m4f_example_against_installed_cross_build
      COMMAND ${CMAKE_COMMAND} -DMODE=installed -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_m4 -DTOOLCHAIN=${CMAKE_TOOLCHAIN_FILE} -DSIZE=${ETA_MCU_SIZE}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_package.cmake)
  endif()
  # Firmware in the loop (the stm32f405 board): the paper team of eta_fil_robot images, one QEMU
  # netduinoplus2 each, on the simulator's medium through eta_team --port m4 of the host build
  # (ETA_HOST_TOOLS_DIR, build/host-release/bin by the preset: `make test` builds it first).
  if(ETA_MCU STREQUAL "stm32f405")
    set(ETA_HOST_TOOLS_DIR "${CMAKE_SOURCE_DIR}/build/host-release/bin" CACHE PATH "the host build's tools (eta_team)")
    set(fil ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_fil.py ${ETA_HOST_TOOLS_DIR}/eta_team ${CMAKE_BINARY_DIR})
    add_test(NAME eta.fil.paper_intdirtgt_matches_sim COMMAND ${fil} match)
    add_test(NAME eta.fil.paper_bernoulli30_matches_sim COMMAND ${fil} match --loss bernoulli:0.3 --seed 1)
    add_test(NAME eta.fil.paper_rounds2_matches_sim COMMAND ${fil} match --rounds 2)
    add_test(NAME eta.fil.paper_method_int_matches_sim COMMAND ${fil} match --method int)
    add_test(NAME eta.fil.paper_auth_burst_dup_delay_matches_sim
      COMMAND ${fil} match --auth --loss burst:0.1,0.5 --loss dup:0.1 --loss delay:0.2 --seed 1)
    add_test(NAME eta.fil.hard_fault_is_named COMMAND ${fil} fault "robot 3: hard fault in step 2 .* at pc 0x" --fil-inject hardfault:3@2)
    add_test(NAME eta.fil.hang_is_named_by_the_watchdog
      COMMAND ${fil} fault "robot 5: watchdog in step 3 .*200 million instructions" --fil-inject hang:5@3 --fil-watchdog-minstr 200)
    add_test(NAME eta.fil.garbage_is_named COMMAND ${fil} fault "robot 2 sent garbage on its serial line" --fil-inject garbage:2@1)
    add_test(NAME eta.fil.silent_image_is_named_by_the_timeout
      COMMAND ${fil} fault "robot 6: no answer to step 1 share within 15 s" --fil-inject hang:6@1 --fil-watchdog-minstr 4000000 --timeout-s 15)
    add_test(NAME eta.fil.sigterm_stops_every_image COMMAND ${fil} sigterm --steps 50)
    # 80 targets in 8 x 8 m: every image's target store (ETA_MAX_TARGETS) fills and answers with
    # its policy (replace the stalest, keep the nearest), bit-identical to the simulator's planners.
    add_test(NAME eta.fil.target_store_full_on_the_images_matches_sim
      COMMAND ${fil} full --scenario random:7:robots=8,width=8,height=8,targets=80,layout=clustered --steps 6)
    set_tests_properties(eta.fil.paper_intdirtgt_matches_sim eta.fil.paper_bernoulli30_matches_sim eta.fil.paper_rounds2_matches_sim
      eta.fil.paper_method_int_matches_sim eta.fil.paper_auth_burst_dup_delay_matches_sim eta.fil.hard_fault_is_named eta.fil.hang_is_named_by_the_watchdog eta.fil.garbage_is_named
      eta.fil.silent_image_is_named_by_the_timeout eta.fil.sigterm_stops_every_image
      eta.fil.target_store_full_on_the_images_matches_sim PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "PASS")
  endif()
  # The heap proof must be able to fail: this image calls malloc and must not link.
  add_executable(eta_mcu_heap_negative EXCLUDE_FROM_ALL m4/heap_negative.cpp)
  target_link_libraries(eta_mcu_heap_negative PRIVATE eta::core)
  eta_mcu_production_executable(eta_mcu_heap_negative)
  add_test(NAME eta.${ETA_MCU}.heap_use_fails_the_link
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target eta_mcu_heap_negative)
  set_tests_properties(eta.${ETA_MCU}.heap_use_fails_the_link PROPERTIES
    PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_malloc'")
endif()

# eta_milp, the host solver tool: output format, exit codes, line-numbered errors.
if(NOT CMAKE_CROSSCOMPILING)
  function(eta_cli_test name expect_rc stream regex)
    add_test(NAME eta.cli.${name} COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:eta_milp> "-DARGS=${ARGN}"
      -DEXPECT_RC=${expect_rc} -DEXPECT_STREAM=${stream} "-DEXPECT_REGEX=${regex}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_cli.cmake)
  endfunction()
  set(bad ${CMAKE_CURRENT_SOURCE_DIR}/data/mps_bad)
  set(data ${CMAKE_SOURCE_DIR}/tests/data/public)
  # End-to-end: the paper's experiment through eta_sim (Table II, pictures, determinism, loss,
  # bad flags) and the exported MILPs against CBC. Release builds only: under the sanitizers the
  # same code runs in the doctest simulation cases, and this run would take many minutes.
  if(ETA_SANITIZE)
    # The paper's scenario, every method, under ASan + UBSan (two periods: about a minute).
    add_test(NAME eta.sim.paper_under_sanitizers COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:eta_sim>
      "-DARGS=--scenario;paper;--method;all;--steps;2;--quiet;--loss;bernoulli:0.2;--loss;corrupt:0.1"
      -DEXPECT_RC=0 -DEXPECT_STREAM=stdout "-DEXPECT_REGEX=Invariant violations[^\n]*: 0\n"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_cli.cmake)
    set_tests_properties(eta.sim.paper_under_sanitizers PROPERTIES TIMEOUT 1200)
  endif()
  if(NOT ETA_SANITIZE)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    find_program(ETA_CBC_EXE cbc)
    add_test(NAME eta.sim.paper_end_to_end
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_sim.py
              $<TARGET_FILE:eta_sim> $<TARGET_FILE:eta_milp> "${ETA_CBC_EXE}")
    set_tests_properties(eta.sim.paper_end_to_end PROPERTIES TIMEOUT 1800)
    # Exchange rounds converge within a period: on 40 generated scenarios x 20 periods, no round
    # makes the team objective worse on average (tests/tools/check_rounds.py, about 15 s).
    add_test(NAME eta.sim.rounds_never_worsen_the_team_objective_on_average
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_rounds.py $<TARGET_FILE:eta_sim> 40)
    set_tests_properties(eta.sim.rounds_never_worsen_the_team_objective_on_average PROPERTIES TIMEOUT 600
      PASS_REGULAR_EXPRESSION "PASS")
    # The opt-in new-ground E and exploring settings explore: on 20 generated scenarios x 20
    # periods each ends with at least 5 points more of the box explored, knows and covers more
    # targets than the default (tests/tools/check_explore.py, ~60 s).
    add_test(NAME eta.sim.new_ground_and_exploring_explore_more_and_cover_more
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_explore.py $<TARGET_FILE:eta_sim> 20 5)
    set_tests_properties(eta.sim.new_ground_and_exploring_explore_more_and_cover_more PROPERTIES TIMEOUT 600
      PASS_REGULAR_EXPRESSION "PASS")
    # Paired comparisons (eta_local_vs_cbc --compare-*, planner::solve_local_world() on each
    # plan() solve's local world): the run's own tuning as the variant reproduces every answer and
    # its work exactly; fewer restarts spend fewer scorings (tests/tools/check_paired.py, ~1 s).
    add_test(NAME eta.sim.paired_comparison_is_exact_and_sees_a_tuning_change
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_paired.py $<TARGET_FILE:eta_local_vs_cbc>)
    set_tests_properties(eta.sim.paired_comparison_is_exact_and_sees_a_tuning_change PROPERTIES PASS_REGULAR_EXPRESSION "PASS")
    # Every local MILP of the paper run against CBC in the same process: the planner's answer
    # has CBC's T on every one and CBC's optimum on at least 90% (36 of 40 measured).
    if(ETA_HAVE_CBC)
      add_test(NAME eta.sim.local_milps_vs_cbc
        COMMAND eta_local_vs_cbc --scenario paper --steps 5 --cbc-seconds 60 --min-optimal-percent 90
                --generic-node-limit 100000)
      set_tests_properties(eta.sim.local_milps_vs_cbc PROPERTIES TIMEOUT 1200)
    endif()
  endif()
  # doctest_lite (the rv32imac suite's harness) reports failures, goes on after a CHECK and ends
  # a test case at a REQUIRE, fails a case at ADD_FAIL_CHECK_AT (the test main's unexpected
  # eta assert): 7 cases, 3 failing, with the values and captures of the failure.
  add_executable(eta_doctest_lite_selftest support/doctest_lite/selftest.cpp)
  target_include_directories(eta_doctest_lite_selftest PRIVATE support/doctest_lite)
  eta_strict_warnings(eta_doctest_lite_selftest)
  add_test(NAME eta.doctest_lite.reports_failures COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:eta_doctest_lite_selftest>
    -DEXPECT_RC=1 -DEXPECT_STREAM=stdout
    "-DEXPECT_REGEX=CHECK\\( one == two \\) is NOT correct!\n  values: CHECK\\( 1 == 2 \\)\n  logged: two := 2\n.*REQUIRE_FALSE\\( true \\) is NOT correct!.*lib/somewhere.hpp:42: ERROR: unexpected eta assert: container_full\n.*test cases: 7 \\| 4 passed \\| 3 failed \\| 0 skipped\n\\[doctest\\] assertions: 15 \\| 12 passed \\| 3 failed"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_cli.cmake)
  # Frame authentication and the attacker (tests/tools/check_attack.py, eta_sim --json): with
  # --auth the allocation is the plain one; forged, replayed and spoofed frames are all refused
  # and change nothing; without authentication a spoofer gets in; the 1,000-period soak.
  if(NOT ETA_SANITIZE)
    set(attack ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_attack.py $<TARGET_FILE:eta_sim>)
    add_test(NAME eta.sim.auth_allocation_equals_plain COMMAND ${attack} equal)
    add_test(NAME eta.sim.attack_forge_with_auth_changes_nothing COMMAND ${attack} attack forge:0.5)
    add_test(NAME eta.sim.attack_replay_with_auth_changes_nothing COMMAND ${attack} attack replay:0.5)
    add_test(NAME eta.sim.attack_spoof_with_auth_changes_nothing COMMAND ${attack} attack spoof:3)
    add_test(NAME eta.sim.attack_spoof_without_auth_steers_the_team COMMAND ${attack} threat spoof:3)
    add_test(NAME eta.sim.soak_16_robots_1000_periods_auth_loss_restarts_forgery COMMAND ${attack} soak)
    set_tests_properties(eta.sim.soak_16_robots_1000_periods_auth_loss_restarts_forgery PROPERTIES TIMEOUT 900)
    # Nothing of a run is lost: an assert, the time limit or SIGTERM stop eta_sim after a step,
    # and the finished steps are written, marked partial (tests/tools/check_partial.py).
    add_test(NAME eta.sim.stopped_runs_keep_their_finished_steps
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_partial.py $<TARGET_FILE:eta_sim>)
    set_tests_properties(eta.sim.stopped_runs_keep_their_finished_steps PROPERTIES PASS_REGULAR_EXPRESSION "OK: ")
    # World stress under the default trap handler (sim_host/tools/stress.py): worlds past every
    # store (targets, obstacles, explored, peers), every method, 100 periods, loss and faults;
    # no trap, no violation, every period planned, the overflows counted. `make stress` runs more.
    foreach(world crowd warehouse generated64)
      add_test(NAME eta.sim.stress_${world}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/sim_host/tools/stress.py $<TARGET_FILE:eta_sim>
                ${CMAKE_CURRENT_BINARY_DIR}/stress --case ${world})
      set_tests_properties(eta.sim.stress_${world} PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "OK: stress")
    endforeach()
  endif()
  eta_cli_test(eta_milp_afiro_line 0 stdout
    "^status optimal objective -464\\.75314(29|3) bound -464\\.75314(29|3) nodes 1 pivots [0-9]+ time_us [0-9]+ factorizations [0-9]+ forced 0 factor_peak [0-9]+ dives 0 dive_lps 0 dive_incumbents 0 improvement_lps 0 improvements 0 cuts 0 probing_fixed 0 propagation_pruned 0 pump_lps 0 pump_incumbents 0 strong_lps 0 strong_closed 0\n$"
    ${data}/netlib/afiro.mps)
  eta_cli_test(eta_milp_solution_written 0 stdout "X01 80\nX02 25\\.5\n"
    ${data}/netlib/afiro.mps --solution /dev/stdout)
  eta_cli_test(eta_milp_solution_unwritable 2 stderr "cannot write /nonexistent-dir/solution.txt"
    ${data}/netlib/afiro.mps --solution /nonexistent-dir/solution.txt)
  eta_cli_test(eta_milp_node_limit 0 stdout "^status node_limit_(feasible|no_incumbent) .* nodes 5 "
    ${data}/miplib3/markshare1.mps --node-limit 5)
  eta_cli_test(eta_milp_bad_number 2 stderr "bad_number\\.mps:6: bad number '2\\.0e'" ${bad}/bad_number.mps)
  eta_cli_test(eta_milp_truncated 2 stderr "truncated\\.mps:8: missing ENDATA" ${bad}/truncated.mps)
  eta_cli_test(eta_milp_bad_row_type 2 stderr "bad_row_type\\.mps:4: unknown row type 'Q'" ${bad}/bad_row_type.mps)
  eta_cli_test(eta_milp_unknown_row 2 stderr "unknown_row\\.mps:8: unknown row 'R9'" ${bad}/unknown_row.mps)
  eta_cli_test(eta_milp_crossed_bounds 2 stderr "column 'X': lower bound above upper bound" ${bad}/crossed_bounds.mps)
  eta_cli_test(eta_milp_missing_file 2 stderr "cannot open" ${bad}/does_not_exist.mps)
  eta_cli_test(eta_milp_unknown_flag 2 stderr "unknown option '--frobnicate'" ${bad}/bad_number.mps --frobnicate)
  eta_cli_test(eta_milp_bad_node_limit 2 stderr "--node-limit needs a positive count" ${bad}/bad_number.mps --node-limit x)
endif()

# The network ports and the team as one process per robot (POSIX hosts).
if(NOT CMAKE_CROSSCOMPILING AND UNIX)
  set(ETA_NET_TEST_SOURCES support/test_main.cpp support/alloc_guard.cpp port/test_udp_port.cpp)
  if(ETA_HAVE_CYCLONEDDS)
    list(APPEND ETA_NET_TEST_SOURCES port/test_dds_port.cpp)
  endif()
  add_executable(eta_net_tests ${ETA_NET_TEST_SOURCES})
  target_link_libraries(eta_net_tests PRIVATE eta::core eta::port_posix_udp doctest::doctest)
  target_link_options(eta_net_tests PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
  if(ETA_HAVE_CYCLONEDDS)
    target_link_libraries(eta_net_tests PRIVATE eta::port_cyclonedds)
    target_compile_definitions(eta_net_tests PRIVATE ETA_CYCLONEDDS_CONFIG="${ETA_CYCLONEDDS_CONFIG}")
  endif()
  eta_strict_warnings(eta_net_tests)
  doctest_discover_tests(eta_net_tests TEST_PREFIX "eta." PROPERTIES TIMEOUT 120
    ENVIRONMENT "CYCLONEDDS_URI=file://${ETA_CYCLONEDDS_CONFIG};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

  # The paper's scenario as 8 eta_node processes over each port on loopback (inside a private
  # network namespace with only lo when run as root), checked against eta_sim with no loss.
  # Real time: each phase (a third of the period) leaves 3-5x the time 8 planners take on 2 cores.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  if(ETA_SANITIZE)
    set(ETA_TEAM_PERIOD_MS 4500)  # about 340 ms per call for 8 planners on 2 cores: 1.5 s phases
  else()
    set(ETA_TEAM_PERIOD_MS 1500)  # about 100 ms per call for 8 planners on 2 cores: 0.5 s phases
  endif()
  set(team_driver ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/net/team_test.py $<TARGET_FILE:eta_team>)
  set(team_logs ${CMAKE_CURRENT_BINARY_DIR}/team_logs)
  # Lock step (eta_team releases each phase when every node is done, over the nodes' stdin and
  # stdout): the same verdict on an idle and on a loaded machine.
  add_test(NAME eta.net.udp.lockstep_paper_team_matches_sim
    COMMAND ${team_driver} --port udp --udp-base 47400 --lockstep --logs ${team_logs}/udp)
  add_test(NAME eta.net.udp.lockstep_two_rounds_team_matches_sim
    COMMAND ${team_driver} --port udp --udp-base 47600 --rounds 2 --lockstep --logs ${team_logs}/udp_2r)
  # Loss on real sockets: the simulator's link models on the received frames, same seed.
  add_test(NAME eta.net.udp.lossy_team_bernoulli30_matches_sim
    COMMAND ${team_driver} --port udp --udp-base 47800 --lockstep --loss bernoulli:0.3 --seed 3 --logs ${team_logs}/udp_loss)
  add_test(NAME eta.net.udp.lossy_team_auth_burst_dup_matches_sim
    COMMAND ${team_driver} --port udp --udp-base 48000 --lockstep --auth --loss burst:0.1,0.4 --loss dup:0.1 --seed 5
            --logs ${team_logs}/udp_loss_auth)
  add_test(NAME eta.net.udp.every_node_stopped_when_one_fails
    COMMAND ${team_driver} --port udp --udp-base 47500 --period-ms ${ETA_TEAM_PERIOD_MS} --logs ${team_logs}/udp_fail
            --occupy 3)
  add_test(NAME eta.net.udp.every_node_stopped_when_they_overrun
    COMMAND ${team_driver} --port udp --udp-base 47700 --steps 1 --period-ms ${ETA_TEAM_PERIOD_MS} --logs ${team_logs}/udp_stuck
            --node ${CMAKE_CURRENT_SOURCE_DIR}/net/stuck_node.sh)
  add_test(NAME eta.net.udp.lockstep_names_the_nodes_that_stop_answering
    COMMAND ${team_driver} --port udp --udp-base 48300 --steps 1 --lockstep --logs ${team_logs}/udp_stuck_ls
            --node ${CMAKE_CURRENT_SOURCE_DIR}/net/stuck_node.sh)
  # Real time: the allocation matches when every phase met its deadline; a run that missed
  # deadlines (a busy machine) is reported as that outcome, not as a mismatch.
  add_test(NAME eta.net.udp.realtime_paper_team_matches_sim_or_reports_deadlines
    COMMAND ${team_driver} --port udp --udp-base 48400 --period-ms ${ETA_TEAM_PERIOD_MS} --logs ${team_logs}/udp_rt)
  set(team_tests eta.net.udp.every_node_stopped_when_one_fails eta.net.udp.every_node_stopped_when_they_overrun
    eta.net.udp.realtime_paper_team_matches_sim_or_reports_deadlines)
  set(lockstep_tests eta.net.udp.lockstep_paper_team_matches_sim eta.net.udp.lockstep_two_rounds_team_matches_sim
    eta.net.udp.lossy_team_bernoulli30_matches_sim eta.net.udp.lossy_team_auth_burst_dup_matches_sim
    eta.net.udp.lockstep_names_the_nodes_that_stop_answering)
  if(ETA_HAVE_CYCLONEDDS)
    add_test(NAME eta.net.dds.lockstep_paper_team_matches_sim
      COMMAND ${team_driver} --port dds --dds-domain 7 --lockstep --logs ${team_logs}/dds)
    add_test(NAME eta.net.dds.lossy_team_bernoulli30_matches_sim
      COMMAND ${team_driver} --port dds --dds-domain 8 --lockstep --loss bernoulli:0.3 --seed 3 --logs ${team_logs}/dds_loss)
    list(APPEND lockstep_tests eta.net.dds.lockstep_paper_team_matches_sim eta.net.dds.lossy_team_bernoulli30_matches_sim)
  endif()
  # The tools' refusals: one line that says what is wrong, and the exit code.
  function(eta_net_cli_test name tool expect_rc regex)
    add_test(NAME eta.net.${name} COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:${tool}> "-DARGS=${ARGN}"
      -DEXPECT_RC=${expect_rc} -DEXPECT_STREAM=stderr "-DEXPECT_REGEX=${regex}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_cli.cmake)
    set_tests_properties(eta.net.${name} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${ETA_CYCLONEDDS_CONFIG}")
  endfunction()
  eta_net_cli_test(udp.node_refuses_a_robot_not_in_the_scenario eta_node 2 "robot 99 is not in the scenario" --id 99)
  eta_net_cli_test(udp.node_needs_an_id eta_node 2 "--id is required" --port udp)
  eta_net_cli_test(udp.team_refuses_a_missing_node eta_team 2 "no eta_node at /nonexistent" --node /nonexistent)
  eta_net_cli_test(udp.team_refuses_a_bad_period eta_team 2 "--period-ms needs an integer in \\[10, 3600000\\]" --period-ms 5)
  if(ETA_HAVE_CYCLONEDDS)
    eta_net_cli_test(dds.node_reports_a_discovery_timeout eta_node 1 "DDS discovery: 0 of 7 peers matched in 300 ms"
      --id 0 --port dds --dds-domain 11 --discovery-timeout-ms 300)
  endif()
  # The run viewer in a real browser (headless Chromium): the paper run with every method, a lossy
  # run (the drops by reason) and a team's page from its nodes' logs. Not under the sanitizers
  # (the page is the same).
  if(NOT ETA_SANITIZE)
    set(view ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/view/check_view.py)
    add_test(NAME eta.view.paper_run_in_chromium
      COMMAND ${view} sim $<TARGET_FILE:eta_sim> ${CMAKE_CURRENT_BINARY_DIR}/view/paper
              --screenshot ${CMAKE_CURRENT_BINARY_DIR}/view/paper.png)
    add_test(NAME eta.view.lossy_run_shows_drops
      COMMAND ${view} sim $<TARGET_FILE:eta_sim> ${CMAKE_CURRENT_BINARY_DIR}/view/lossy --method intdirtgt
              --loss corrupt:0.2)
    add_test(NAME eta.view.team_page_from_node_logs
      COMMAND ${view} team $<TARGET_FILE:eta_team> ${CMAKE_CURRENT_BINARY_DIR}/view/team --steps 2 --udp-base 47900)
    set_tests_properties(eta.view.team_page_from_node_logs PROPERTIES RUN_SERIAL ON)
  endif()
  # The CMake package and add_subdirectory, as a firmware project consumes eta
  # (examples/minimal_firmware, run: one planner period to a plan).
  foreach(mode installed subdirectory)
    add_test(NAME eta.package.host_example_${mode}
      COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_package.cmake)
    set_tests_properties(eta.package.host_example_${mode} PROPERTIES TIMEOUT 600)
  endforeach()
  # The published figures (scripts/results.py): every generated block of README.md and docs/*.md
  # is what docs/results/*.json gives, and this build measures what docs/results/host.json says
  # (the paper run's trace hashes and frames, the solver's nodes and pivots on the shared instances).
  get_filename_component(eta_build_name ${CMAKE_BINARY_DIR} NAME)
  add_test(NAME eta.docs.pages_match_the_results
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/results.py render --check)
  add_test(NAME eta.docs.hand_edited_figure_fails_the_check
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_results_tamper.py ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/results_tamper)
  if(eta_build_name STREQUAL "host-release")
    add_test(NAME eta.docs.host_results_match_this_build
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/results.py check-build host ${CMAKE_BINARY_DIR})
    set_tests_properties(eta.docs.host_results_match_this_build PROPERTIES TIMEOUT 600)
  endif()
  # lib/ includes only lib/include, the allowed standard headers and Eigen (no port, no sim_host).
  add_test(NAME eta.lib.includes_stay_inside_lib
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_includes.py ${CMAKE_SOURCE_DIR})
  # Every doctest case of the host binaries is a ctest test that runs it.
  add_test(NAME eta.tests.every_doctest_case_runs_under_ctest
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_discovered.py ${CMAKE_CTEST_COMMAND}
            ${CMAKE_BINARY_DIR} "eta." $<TARGET_FILE:eta_tests> $<TARGET_FILE:eta_net_tests>)
  # Real time alone on the machine (its phases must not compete with other tests for the cores);
  # lock step runs beside anything.
  set_tests_properties(${team_tests} PROPERTIES RUN_SERIAL ON TIMEOUT 600
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  set_tests_properties(${lockstep_tests} PROPERTIES TIMEOUT 900
    ENVIRONMENT "CYCLONEDDS_URI=file://${ETA_CYCLONEDDS_CONFIG};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  # Cyclone DDS teams beside the ASan suite stalled at times (a node silent for 30 s after its
  # last step: 1 in 174 on a fresh clone, 2 in 8 parallel reruns; every serial run passed): run
  # them alone until that stall is understood.
  if(ETA_HAVE_CYCLONEDDS)
    set_tests_properties(eta.net.dds.lockstep_paper_team_matches_sim eta.net.dds.lossy_team_bernoulli30_matches_sim
      PROPERTIES RUN_SERIAL ON)
  endif()
endif()
