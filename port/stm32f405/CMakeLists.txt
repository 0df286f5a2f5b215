# Board support for the STM32F405 (QEMU's netduinoplus2; the Crazyflie 2.x's MCU): the shared
# Arm start-up and board functions (../arm_common) with the board's memory map, its USART1
# driver, and the robot firmware of the firmware-in-the-loop team (eta_fil_robot).
set(ETA_BOARD_LDSCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld)
set(ETA_BOARD_DEFINES ETA_BOARD_IRQS=82 ETA_BOARD_USART1_IRQ=37)
include(${CMAKE_CURRENT_SOURCE_DIR}/../arm_common/board.cmake)

add_library(eta_board_stm32f405 STATIC usart.cpp)
target_include_directories(eta_board_stm32f405 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eta_board_stm32f405 PUBLIC eta::port_serial)
eta_embedded_profile(eta_board_stm32f405)

add_executable(eta_fil_robot fil_robot.cpp)
target_include_directories(eta_fil_robot PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/mcu)  # instruction_clock.hpp
target_compile_definitions(eta_fil_robot PRIVATE ETA_MCU_INSTR_PER_TICK=${ETA_MCU_INSTR_PER_TICK}
  ETA_MCU_INSTR_PER_TICK_DEN=${ETA_MCU_INSTR_PER_TICK_DEN})
target_link_libraries(eta_fil_robot PRIVATE eta::core eta_board_stm32f405)
eta_strict_warnings(eta_fil_robot)
eta_mcu_production_executable(eta_fil_robot)
