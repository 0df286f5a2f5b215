# The images every MCU target links, through its board's eta_mcu_production_executable:
# the production image (examples/minimal_firmware: one static planner, one period on the null
# port), the same with main's result reported through semihosting, and the whole library.
add_executable(eta_mcu_image ${PROJECT_SOURCE_DIR}/examples/minimal_firmware/main.cpp)
target_link_libraries(eta_mcu_image PRIVATE eta::core eta::port_null)
eta_strict_warnings(eta_mcu_image)
eta_mcu_production_executable(eta_mcu_image)
# The same image with a start-up that reports main's result (ctest eta.<mcu>.production_image_runs_a_period).
add_executable(eta_mcu_image_check ${PROJECT_SOURCE_DIR}/examples/minimal_firmware/main.cpp)
target_link_libraries(eta_mcu_image_check PRIVATE eta::core eta::port_null)
eta_strict_warnings(eta_mcu_image_check)
eta_mcu_production_executable(eta_mcu_image_check EXIT_SEMIHOSTING)

add_executable(eta_mcu_whole_library empty_main.cpp)
target_link_libraries(eta_mcu_whole_library PRIVATE eta::core eta::port_null)
eta_mcu_production_executable(eta_mcu_whole_library)
target_link_options(eta_mcu_whole_library PRIVATE -Wl,--no-gc-sections -Wl,--whole-archive
  $<TARGET_FILE:eta_core> $<TARGET_FILE:eta_port_null> -Wl,--no-whole-archive)
