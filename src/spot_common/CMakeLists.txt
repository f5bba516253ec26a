cmake_minimum_required(VERSION 3.16)
project(spot_common VERSION 0.1.0 LANGUAGES NONE)
include(CMakePackageConfigHelpers)
set(SPOT_COMMON_CMAKE_DIR share/spot_common/cmake)
install(FILES cmake/spot_package.cmake cmake/PackageConfig.cmake.in DESTINATION ${SPOT_COMMON_CMAKE_DIR})
install(PROGRAMS cmake/spot_cli_case.sh DESTINATION ${SPOT_COMMON_CMAKE_DIR})
install(FILES cmake/spot_hostile_inputs.cmake DESTINATION ${SPOT_COMMON_CMAKE_DIR})
configure_package_config_file(cmake/spot_commonConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/spot_commonConfig.cmake
  INSTALL_DESTINATION ${SPOT_COMMON_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/spot_commonConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spot_commonConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/spot_commonConfigVersion.cmake
  DESTINATION ${SPOT_COMMON_CMAKE_DIR})
install(FILES package.xml DESTINATION share/spot_common)
