cmake_minimum_required(VERSION 3.16)
project(footstep_planner VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(gcs_core 0.1 REQUIRED)
find_package(terrain_io 0.1 REQUIRED)
find_package(spot_io 0.1 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)

spot_add_library(footstep_planner
  src/planner_options.cc
  src/footstep_graph.cc
  src/planner.cc
  src/replanner.cc
  src/foot_reach.cc
  src/plan_validator.cc
  src/plan_file.cc)
target_link_libraries(footstep_planner PUBLIC gcs_core::gcs_core terrain_io::terrain_io Eigen3::Eigen
  PRIVATE spot_io::spot_io nlohmann_json::nlohmann_json)

add_executable(footstep_plan apps/footstep_plan.cc)
target_link_libraries(footstep_plan PRIVATE footstep_planner spot_io::spot_io CLI11::CLI11)

spot_install_package(TARGETS footstep_planner footstep_plan
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" "gcs_core 0.1" "terrain_io 0.1")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(footstep_planner_test
    SOURCES test/planner_test.cc test/course_test.cc
    LIBS footstep_planner nlohmann_json::nlohmann_json)
  spot_add_gtest(replanner_test
    SOURCES test/replanner_test.cc
    LIBS footstep_planner)
  spot_add_gtest(octomap_terrain_test
    SOURCES test/octomap_terrain_test.cc
    LIBS footstep_planner terrain_io::terrain_io)
  # CLI exit codes (exact values), run against the built executable.
  set(_cli $<TARGET_FILE:footstep_plan>)
  set(_d ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
  set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  function(cli_test name code)
    add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} -DEXPECT=${code} -DOUT=${_o}/${name}.json
      -P ${CMAKE_CURRENT_SOURCE_DIR}/test/expect_exit.cmake ${_cli} ${ARGN})
  endfunction()
  file(MAKE_DIRECTORY ${_o})
  cli_test(default_ok 0 --out ${_o}/default_ok.json --svg ${_o}/default_ok.svg)
  cli_test(bad_json 2 --terrain ${_d}/bad_json.json --out ${_o}/bad_json.json)
  cli_test(missing_file 2 --terrain ${_d}/does_not_exist.json --out ${_o}/missing_file.json)
  cli_test(start_off_stones 2 --terrain ${_d}/start_off_stones.json --out ${_o}/start_off_stones.json)
  cli_test(unreachable_goal 3 --terrain ${_d}/unreachable_goal.json --out ${_o}/unreachable_goal.json)
  cli_test(bad_step 2 --step -1 --out ${_o}/bad_step.json)
  cli_test(bad_heading 2 --heading up --out ${_o}/bad_heading.json)
  cli_test(bad_option 2 --no-such-option --out ${_o}/bad_option.json)
  cli_test(cbc_only_without_exact 2 --cbc-only --out ${_o}/cbc_only_without_exact.json)
  include(test/bad_input.cmake)
endif()

find_package(benchmark QUIET)
if(SPOT_BUILD_BENCHMARKS AND benchmark_FOUND)
  add_executable(footstep_bench bench/footstep_bench.cc)
  target_link_libraries(footstep_bench PRIVATE footstep_planner benchmark::benchmark)
  add_executable(footstep_compare bench/footstep_compare.cc)
  target_link_libraries(footstep_compare PRIVATE footstep_planner spot_io::spot_io)
  add_executable(footstep_families bench/footstep_families.cc)
  target_link_libraries(footstep_families PRIVATE footstep_planner spot_io::spot_io)
  add_executable(footstep_replan bench/footstep_replan.cc)
  target_link_libraries(footstep_replan PRIVATE footstep_planner spot_io::spot_io)
  install(TARGETS footstep_bench footstep_compare footstep_families footstep_replan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
