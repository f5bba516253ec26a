cmake_minimum_required(VERSION 3.16)
project(terrain_io VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)

spot_add_library(terrain_io
  src/convex_polygon.cc
  src/stone.cc
  src/terrain.cc
  src/terrain_error.cc
  src/terrain_file.cc
  src/terrain_generator.cc)
# nlohmann_json is an implementation detail: no public header includes it.
target_link_libraries(terrain_io PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)

add_executable(terrain_gen apps/terrain_gen.cc)
target_link_libraries(terrain_gen PRIVATE terrain_io CLI11::CLI11)

spot_install_package(TARGETS terrain_io terrain_gen DEPENDENCIES "Eigen3 3.3 NO_MODULE")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(terrain_io_test
    SOURCES test/stone_test.cc test/terrain_test.cc test/terrain_file_test.cc
            test/terrain_generator_test.cc test/test_utilities.cc
    LIBS terrain_io)

  # Helper for the CLI tests: loads a terrain file, exit code 0 iff it is valid.
  add_executable(terrain_check test/terrain_check.cc)
  target_link_libraries(terrain_check PRIVATE terrain_io)

  # CLI tests: each runs terrain_gen through test/run_cli.cmake, which checks the exact exit
  # code, that a successful run writes a file terrain_check can load, and that a failed run leaves
  # no output (nor temporary) file behind. Arguments are '|'-separated.
  #   terrain_gen_cli_test(name expected_exit_code args [OUT file] [NO_OUT])
  function(terrain_gen_cli_test name expected args)
    cmake_parse_arguments(ARG "NO_OUT" "OUT" "" ${ARGN})
    if(NOT ARG_OUT)
      set(ARG_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_test/${name}.json)
    endif()
    set(_no_out 0)
    if(ARG_NO_OUT)
      set(_no_out 1)
    endif()
    add_test(NAME terrain_gen_cli_${name}
      COMMAND ${CMAKE_COMMAND}
        -DTERRAIN_GEN=$<TARGET_FILE:terrain_gen>
        -DTERRAIN_CHECK=$<TARGET_FILE:terrain_check>
        -DOUT=${ARG_OUT}
        -DNO_OUT=${_no_out}
        -DEXPECTED=${expected}
        "-DARGS=${args}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/test/run_cli.cmake)
  endfunction()
  terrain_gen_cli_test(default_ok 0 "--kind|default")
  terrain_gen_cli_test(grid_ok 0 "--kind|grid|--rows|4|--cols|7|--rotation-deg|20|--jitter|0.2|--missing|0.2|--seed|42|--shrink|0.02")
  terrain_gen_cli_test(symmetric_ok 0 "--kind|symmetric|--shrink|0.05")
  terrain_gen_cli_test(help_ok 0 "--help" NO_OUT)
  terrain_gen_cli_test(negative_gap 2 "--gap|-0.1")
  terrain_gen_cli_test(missing_above_one 2 "--missing|1.5")
  terrain_gen_cli_test(missing_negative 2 "--missing|-0.01")
  terrain_gen_cli_test(zero_rows 2 "--rows|0")
  terrain_gen_cli_test(jitter_one 2 "--jitter|1")
  terrain_gen_cli_test(bad_kind 2 "--kind|spiral")
  terrain_gen_cli_test(not_a_number 2 "--stone-size|big")
  terrain_gen_cli_test(unknown_option 2 "--frobnicate|1")
  terrain_gen_cli_test(shrink_removes_start 2 "--shrink|0.3")
  terrain_gen_cli_test(shrink_removes_start_default 2 "--kind|default|--shrink|0.35")
  terrain_gen_cli_test(no_out 2 "--kind|grid" NO_OUT)
  terrain_gen_cli_test(unwritable_out 1 "--kind|default"
    OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_test/no_such_dir/t.json)
endif()
