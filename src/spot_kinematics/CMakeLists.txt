cmake_minimum_required(VERSION 3.16)
project(spot_kinematics VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)          # no version: urdfdom ships no version file
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spot_io 0.1 REQUIRED)
find_package(terrain_io 0.1 REQUIRED)  # the terrain reader (one set of validation rules)

spot_add_library(spot_kinematics
  src/model.cc
  src/kinematics.cc
  src/inverse_kinematics.cc
  src/body_pose.cc
  src/gait.cc
  src/gait_io.cc
  src/gait_svg.cc
  src/straight_plan.cc
  src/leg_clearance.cc)
target_link_libraries(spot_kinematics PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model nlohmann_json::nlohmann_json spot_io::spot_io
          terrain_io::terrain_io)
# The installed URDF first, the source tree as the fallback (build-tree tests, uninstalled use).
target_compile_definitions(spot_kinematics PRIVATE
  SPOT_KINEMATICS_INSTALL_URDF="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/spot_kinematics/urdf/spot.urdf"
  SPOT_KINEMATICS_SOURCE_URDF="${CMAKE_CURRENT_SOURCE_DIR}/urdf/spot.urdf")

add_executable(spot_gait apps/spot_gait.cc)
target_link_libraries(spot_gait PRIVATE spot_kinematics spot_io::spot_io CLI11::CLI11)

install(FILES urdf/spot.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_kinematics/urdf)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_kinematics)
spot_install_package(TARGETS spot_kinematics spot_gait DEPENDENCIES "Eigen3 3.3 NO_MODULE")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_kinematics_test
    SOURCES test/model_test.cc test/kinematics_test.cc test/ik_test.cc test/gait_test.cc
      test/gait_limits_test.cc test/gait_file_test.cc test/leg_clearance_test.cc
    LIBS spot_kinematics)
  target_compile_definitions(spot_kinematics_test PRIVATE
    SPOT_KINEMATICS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    SPOT_GAIT_EXE="$<TARGET_FILE:spot_gait>")
  add_dependencies(spot_kinematics_test spot_gait)
  include(test/bad_input.cmake)
endif()

find_package(benchmark QUIET)
if(SPOT_BUILD_BENCHMARKS AND benchmark_FOUND)
  add_executable(spot_kinematics_bench bench/spot_kinematics_bench.cc)
  target_link_libraries(spot_kinematics_bench PRIVATE spot_kinematics benchmark::benchmark)
  target_compile_definitions(spot_kinematics_bench PRIVATE
    SPOT_KINEMATICS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  install(TARGETS spot_kinematics_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
