# The images every MCU target links, through its board's eta_mcu_production_executable:
# the production image (examples/minimal_firmware: one static planner, one period on the null
# port), the same with main's result reported through semihosting, and the whole library.
# One production image per capacity rung (docs/capacity.md): eta_mcu_image (DefaultConfig),
# eta_mcu_image_medium (MediumConfig), eta_mcu_image_small (SmallConfig).
foreach(rung IN LISTS ETA_CAPACITY_RUNGS)
  eta_rung_suffix(${rung} suffix)
  add_executable(eta_mcu_image${suffix} ${PROJECT_SOURCE_DIR}/examples/minimal_firmware/main.cpp)
  target_link_libraries(eta_mcu_image${suffix} PRIVATE eta::core eta::port_null)
  target_compile_definitions(eta_mcu_image${suffix} PRIVATE ETA_FIRMWARE_CONFIG=${rung})
  eta_strict_warnings(eta_mcu_image${suffix})
  eta_mcu_production_executable(eta_mcu_image${suffix})
  # The same image with a start-up that reports main's result (ctest eta.<mcu>.production_image_runs_a_period).
  add_executable(eta_mcu_image${suffix}_check ${PROJECT_SOURCE_DIR}/examples/minimal_firmware/main.cpp)
  target_link_libraries(eta_mcu_image${suffix}_check PRIVATE eta::core eta::port_null)
  target_compile_definitions(eta_mcu_image${suffix}_check PRIVATE ETA_FIRMWARE_CONFIG=${rung})
  eta_strict_warnings(eta_mcu_image${suffix}_check)
  eta_mcu_production_executable(eta_mcu_image${suffix}_check EXIT_SEMIHOSTING)
endforeach()

add_executable(eta_mcu_whole_library empty_main.cpp)
target_link_libraries(eta_mcu_whole_library PRIVATE eta::core eta::port_null)
eta_mcu_production_executable(eta_mcu_whole_library)
target_link_options(eta_mcu_whole_library PRIVATE -Wl,--no-gc-sections -Wl,--whole-archive
  $<TARGET_FILE:eta_core> $<TARGET_FILE:eta_port_null> -Wl,--no-whole-archive)
