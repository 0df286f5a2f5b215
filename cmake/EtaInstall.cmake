# `cmake --install`: the headers, eta::core, the port API and the ports built here, and the
# CMake package (find_package(eta 0.5)). eta::port_cyclonedds is not installed: it links the
# idlc-generated type support privately (a consumer of DDS builds eta from source).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(ETA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/eta)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/ ${PROJECT_SOURCE_DIR}/port/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(ETA_INSTALLED_TARGETS eta_core eta_port_api eta_port_null eta_port_serial)
if(TARGET eta_port_posix_udp)
  list(APPEND ETA_INSTALLED_TARGETS eta_port_posix_udp)
endif()
install(TARGETS ${ETA_INSTALLED_TARGETS} EXPORT etaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT etaTargets NAMESPACE eta:: DESTINATION ${ETA_INSTALL_CMAKEDIR})
if(TARGET eta_eigen)  # eta::eigen, loaded by etaConfig.cmake only where Eigen 3.4 is found
  install(TARGETS eta_eigen EXPORT etaEigenTargets)
  install(EXPORT etaEigenTargets NAMESPACE eta:: DESTINATION ${ETA_INSTALL_CMAKEDIR})
endif()

set(ETA_PACKAGE_TARGET "${ETA_MCU}")  # empty on the host
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/etaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/etaConfig.cmake INSTALL_DESTINATION ${ETA_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API. The version file also refuses a package built for
# another pointer size (a cross build's package found by a host project, or the reverse).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/etaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/etaConfig.cmake ${PROJECT_BINARY_DIR}/etaConfigVersion.cmake
  DESTINATION ${ETA_INSTALL_CMAKEDIR})
