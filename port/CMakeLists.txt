add_library(eta_port_api INTERFACE)
add_library(eta::port_api ALIAS eta_port_api)
target_include_directories(eta_port_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(eta_port_api INTERFACE eta::core)

add_library(eta_port_null STATIC null/null_port.cpp)
add_library(eta::port_null ALIAS eta_port_null)
target_link_libraries(eta_port_null PUBLIC eta::port_api)
eta_embedded_profile(eta_port_null)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(mps2_an386)
endif()
