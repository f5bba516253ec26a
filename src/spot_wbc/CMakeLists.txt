cmake_minimum_required(VERSION 3.16)
project(spot_wbc VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spot_kinematics REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)   # no CMake config (BUILD_FACTS 2)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spot_io 0.1 REQUIRED)

spot_add_library(spot_wbc
  src/nlp.cc
  src/rotation.cc
  src/centroidal_chain.cc
  src/constraints.cc
  src/ipopt_solver.cc
  src/step_problem.cc
  src/gait_input.cc
  src/trajectory.cc)
target_link_libraries(spot_wbc PUBLIC Eigen3::Eigen spot_kinematics::spot_kinematics
  PRIVATE PkgConfig::IPOPT nlohmann_json::nlohmann_json spot_io::spot_io)

add_executable(spot_wbc_cli apps/spot_wbc.cc)
set_target_properties(spot_wbc_cli PROPERTIES OUTPUT_NAME spot_wbc)
target_link_libraries(spot_wbc_cli PRIVATE spot_wbc spot_io::spot_io CLI11::CLI11)

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_wbc)
spot_install_package(TARGETS spot_wbc spot_wbc_cli
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" "spot_kinematics")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_wbc_test
    SOURCES test/nlp_test.cc test/chain_test.cc test/jacobian_test.cc test/step_test.cc
            test/gait_test.cc test/dense_test.cc test/cli_test.cc
    LIBS spot_wbc)
  target_compile_definitions(spot_wbc_test PRIVATE
    SPOT_WBC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    SPOT_WBC_EXE="$<TARGET_FILE:spot_wbc_cli>")
  add_dependencies(spot_wbc_test spot_wbc_cli)
  include(test/bad_input.cmake)
endif()

if(SPOT_BUILD_BENCHMARKS)
  add_executable(spot_wbc_bench bench/spot_wbc_bench.cc)
  target_link_libraries(spot_wbc_bench PRIVATE spot_wbc spot_io::spot_io)
  install(TARGETS spot_wbc_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
