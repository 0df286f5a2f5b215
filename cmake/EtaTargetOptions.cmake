# Options applied to eta's own targets only (never exported to consumers).

# -Wfloat-equal is left out: the simplex tests exact zeros on purpose (sparsity, bound sides).
set(ETA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wnull-dereference -Wextra-semi -Wvla -Wold-style-cast -Wcast-align -Wdouble-promotion
  -Wundef -Wimplicit-fallthrough)

# Strict warnings (+ -Werror with ETA_WERROR) on one of our targets.
function(eta_strict_warnings target)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${ETA_WARNINGS}>)
  if(ETA_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
endfunction()

# The embedded profile of lib/ and port/: no exceptions, no RTTI, no thread-safe statics.
function(eta_embedded_profile target)
  eta_strict_warnings(${target})
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>
    -ffp-contract=off)  # no fused multiply-add: the same bits on every target
  if(CMAKE_CROSSCOMPILING)
    target_compile_options(${target} PRIVATE -fstack-usage -fcallgraph-info=su)
  endif()
endfunction()

# The capacity ladder (lib/include/eta/planner/planner.hpp): one production image, one recording
# (benchmarks/mcu/paper_calls<suffix>.inc) and one replay per rung, named by eta_rung_suffix().
set(ETA_CAPACITY_RUNGS DefaultConfig MediumConfig SmallConfig)
# The suffix of a rung's targets and files: "" for DefaultConfig, "_medium" for MediumConfig, ...
function(eta_rung_suffix config out)
  if(config STREQUAL "DefaultConfig")
    set(${out} "" PARENT_SCOPE)
  else()
    string(REPLACE "Config" "" name ${config})
    string(TOLOWER ${name} name)
    set(${out} "_${name}" PARENT_SCOPE)
  endif()
endfunction()
