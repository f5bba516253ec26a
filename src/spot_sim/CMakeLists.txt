cmake_minimum_required(VERSION 3.16)
project(spot_sim VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spot_kinematics 0.1 REQUIRED)
find_package(spot_control 0.1 REQUIRED)
find_package(terrain_io 0.1 REQUIRED)
find_package(spot_view 0.1 REQUIRED)   # the CLI writes the run's replay.html
find_package(spot_io 0.1 REQUIRED)
find_package(urdfdom REQUIRED)          # no version: urdfdom ships no version file
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Double-precision Bullet (adds -DBT_USE_DOUBLE_PRECISION, links the *-float64 libraries).
# Linked PRIVATE: no public header includes a Bullet header (the simulator is a pimpl).
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)

spot_add_library(spot_sim
  src/multibody_builder.cc
  src/pd_joint_constraint.cc
  src/simulator.cc
  src/runner.cc
  src/sim_io.cc
  src/benchmark_field.cc)
target_link_libraries(spot_sim
  PUBLIC Eigen3::Eigen spot_kinematics::spot_kinematics spot_control::spot_control terrain_io::terrain_io
         spot_io::spot_io
  PRIVATE PkgConfig::BULLET64 urdfdom::urdfdom_model nlohmann_json::nlohmann_json)

add_executable(spot_sim_cli apps/spot_sim.cc)
set_target_properties(spot_sim_cli PROPERTIES OUTPUT_NAME spot_sim)
target_link_libraries(spot_sim_cli PRIVATE spot_sim spot_view::spot_view CLI11::CLI11)

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_sim)
spot_install_package(TARGETS spot_sim spot_sim_cli
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" "spot_kinematics 0.1" "spot_control 0.1" "terrain_io 0.1"
               "spot_io 0.1")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_sim_test
    SOURCES test/builder_test.cc test/sim_test.cc test/io_test.cc test/robot_test.cc
    LIBS spot_sim)
  # The builder test reads Bullet's own state through the internal header.
  target_include_directories(spot_sim_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(spot_sim_test PRIVATE PkgConfig::BULLET64 urdfdom::urdfdom_model)
  target_compile_definitions(spot_sim_test PRIVATE SPOT_SIM_EXE="$<TARGET_FILE:spot_sim_cli>"
    SPOT_SIM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_out")
  add_dependencies(spot_sim_test spot_sim_cli)
  include(test/bad_input.cmake)
endif()

find_package(benchmark QUIET)
if(SPOT_BUILD_BENCHMARKS AND benchmark_FOUND)
  add_executable(spot_sim_bench bench/spot_sim_bench.cc)
  target_link_libraries(spot_sim_bench PRIVATE spot_sim benchmark::benchmark)
  target_include_directories(spot_sim_bench PRIVATE test)
  install(TARGETS spot_sim_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

