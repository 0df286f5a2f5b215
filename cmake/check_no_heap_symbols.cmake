# cmake -DNM=arm-none-eabi-nm -DIMAGE=file.elf -P check_no_heap_symbols.cmake
# Fails if the image defines or references any allocator entry point.
execute_process(COMMAND ${NM} ${IMAGE} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${IMAGE}")
endif()
string(REGEX MATCHALL "[ \t](_?_?(malloc|calloc|realloc|free|_malloc_r|_calloc_r|_realloc_r|_free_r|_sbrk|_sbrk_r|_Znwj|_Znaj|_Znwm|_Znam))\n" hits "${syms}\n")
if(hits)
  message(FATAL_ERROR "allocator symbols in ${IMAGE}:${hits}")
endif()
message(STATUS "no allocator symbols in ${IMAGE}")
