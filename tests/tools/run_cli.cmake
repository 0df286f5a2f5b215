# cmake -DCMD=prog "-DARGS=a;b" -DEXPECT_RC=N -DEXPECT_REGEX=re [-DEXPECT_STREAM=stdout|stderr] -P run_cli.cmake
# Runs a command-line tool and checks its exit code and one line of its output.
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}\nstdout: ${out}\nstderr: ${err}")
endif()
if(EXPECT_STREAM STREQUAL "stderr")
  set(text "${err}")
else()
  set(text "${out}")
endif()
if(NOT text MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "output does not match '${EXPECT_REGEX}'\nstdout: ${out}\nstderr: ${err}")
endif()
