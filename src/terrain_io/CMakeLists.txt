cmake_minimum_required(VERSION 3.16)
project(terrain_io VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)  # Un-namespaced imported targets: octomap, octomath.
find_package(Boost 1.71 REQUIRED)  # Header-only Boost.Geometry (Boost::headers).
find_package(spot_io 0.1 REQUIRED)

set(TERRAIN_IO_SOURCES
  src/atomic_file.cc
  src/convex_decomposition.cc
  src/convex_polygon.cc
  src/height_map.cc
  src/octomap_io.cc
  src/region_outline.cc
  src/region_segmentation.cc
  src/stone.cc
  src/stone_extraction.cc
  src/terrain.cc
  src/terrain_error.cc
  src/terrain_file.cc
  src/terrain_generator.cc
  src/terrain_family.cc)
spot_add_library(terrain_io ${TERRAIN_IO_SOURCES})
# nlohmann_json, OctoMap and Boost.Geometry are implementation details: no public header
# includes them.
target_link_libraries(terrain_io PUBLIC Eigen3::Eigen
  PRIVATE spot_io::spot_io nlohmann_json::nlohmann_json octomap Boost::headers)

# GCC 12 reports -Wmaybe-uninitialized inside Boost 1.74's overlay rescaling (a known false
# positive of Boost.Geometry's robust_policy), at our call sites.
set_source_files_properties(src/convex_decomposition.cc PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")

add_executable(terrain_gen apps/terrain_gen.cc)
target_link_libraries(terrain_gen PRIVATE terrain_io spot_io::spot_io CLI11::CLI11)
add_executable(octomap_to_terrain apps/octomap_to_terrain.cc)
target_link_libraries(octomap_to_terrain PRIVATE terrain_io spot_io::spot_io CLI11::CLI11)
add_executable(terrain_to_octomap apps/terrain_to_octomap.cc)
target_link_libraries(terrain_to_octomap PRIVATE terrain_io spot_io::spot_io CLI11::CLI11)

# The speed benchmark (not installed): a 10 m x 10 m scene at 2 cm to stones, per stage.
if(SPOT_BUILD_BENCHMARKS)
  add_executable(terrain_io_octomap_bench bench/octomap_bench.cc)
  target_link_libraries(terrain_io_octomap_bench PRIVATE terrain_io spot_io::spot_io)
endif()

spot_install_package(TARGETS terrain_io terrain_gen octomap_to_terrain terrain_to_octomap
  DEPENDENCIES "Eigen3 3.3 NO_MODULE")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(terrain_io_test
    SOURCES test/stone_test.cc test/terrain_test.cc test/terrain_file_test.cc
            test/terrain_generator_test.cc test/terrain_family_test.cc test/test_utilities.cc
    LIBS terrain_io)

  # The OctoMap pipeline tests build trees with OctoMap and measure areas with Boost.Geometry.
  spot_add_gtest(terrain_io_octomap_test
    SOURCES test/octomap_io_test.cc test/segmentation_test.cc test/convex_decomposition_test.cc
            test/round_trip_test.cc test/octomap_test_utilities.cc
            test/geometry_test_utilities.cc test/test_utilities.cc
    LIBS terrain_io octomap Boost::headers)
  set_source_files_properties(test/geometry_test_utilities.cc PROPERTIES
    COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")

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
  terrain_gen_cli_test(heights_ok 0 "--kind|grid|--heights|0.3|--seed|3")
  terrain_gen_cli_test(heights_negative 2 "--heights|-0.1")
  terrain_gen_cli_test(symmetric_ok 0 "--kind|symmetric|--shrink|0.05")
  terrain_gen_cli_test(family_field_ok 0 "--family|field|--seed|3")
  terrain_gen_cli_test(family_scaled_ok 0 "--family|heights|--rows|6|--cols|12|--seed|1")
  terrain_gen_cli_test(family_unknown 2 "--family|spiral")
  terrain_gen_cli_test(family_with_kind 2 "--family|wide|--kind|grid")
  terrain_gen_cli_test(family_zero_cols 2 "--family|wide|--cols|0")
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
  terrain_gen_cli_test(unwritable_out 2 "--kind|default"
    OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_test/no_such_dir/t.json)

  # OctoMap CLI tests. A fixture writes the OctoMap test files (valid, truncated, corrupted,
  # empty, free-only, steep, specks, not an OctoMap) into octomap_files/; every test runs a
  # command through test/run_command.cmake (exact exit code, output present iff success, no
  # temporary file left, stdout/stderr patterns, the output loadable).
  add_executable(make_octomap_test_files test/make_octomap_test_files.cc
    test/octomap_test_utilities.cc)
  target_link_libraries(make_octomap_test_files PRIVATE terrain_io octomap)
  set(_files ${CMAKE_CURRENT_BINARY_DIR}/octomap_files)
  set(_cli_out ${CMAKE_CURRENT_BINARY_DIR}/octomap_cli_test)
  add_test(NAME octomap_test_files COMMAND make_octomap_test_files ${_files})
  set_tests_properties(octomap_test_files PROPERTIES FIXTURES_SETUP octomap_files)
  #   octomap_cli_test(name expected_exit_code "prog|args" [OUT file] [CHECK "prog|args"]
  #                    [STDOUT regex] [STDERR regex])
  function(octomap_cli_test name expected command)
    cmake_parse_arguments(ARG "" "OUT;CHECK;STDOUT;STDERR" "" ${ARGN})
    set(_args -DCOMMAND=${command} -DEXPECTED=${expected})
    if(ARG_OUT)
      list(APPEND _args -DOUT=${ARG_OUT})
    endif()
    if(ARG_CHECK)
      list(APPEND _args -DCHECK=${ARG_CHECK})
    endif()
    if(DEFINED ARG_STDOUT)
      list(APPEND _args -DSTDOUT_REGEX=${ARG_STDOUT})
    endif()
    if(DEFINED ARG_STDERR)
      list(APPEND _args -DSTDERR_REGEX=${ARG_STDERR})
    endif()
    add_test(NAME octomap_cli_${name}
      COMMAND ${CMAKE_COMMAND} ${_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/test/run_command.cmake)
    set_tests_properties(octomap_cli_${name} PROPERTIES FIXTURES_REQUIRED octomap_files)
  endfunction()
  set(_o2t $<TARGET_FILE:octomap_to_terrain>)
  set(_t2o $<TARGET_FILE:terrain_to_octomap>)
  set(_check $<TARGET_FILE:terrain_check>)
  # valid.json: 3 x 5 stones of 0.4 m, pitch 0.5 m; the start stone is at (0, 0).
  set(_start "--start-left|-0.02,0.05|--start-right|-0.02,-0.05|--goal|1.75,-0.75,2.25,0.75")
  octomap_cli_test(to_terrain_ok 0 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/t.json|${_start}"
    OUT ${_cli_out}/t.json CHECK ${_check}
    STDOUT "height map [0-9]+ x [0-9]+ cells.*15 regions.*15 stones.*terrain with start and goal.*time: read")
  octomap_cli_test(to_terrain_ot_ok 0 "${_o2t}|--in|${_files}/valid.ot|--out|${_cli_out}/ot.json|--margin|0.05"
    OUT ${_cli_out}/ot.json CHECK "${_check}|--stones" STDOUT "full \\(.ot\\).*stones only")
  octomap_cli_test(to_terrain_options_ok 0 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/o.json|--max-step|0.03|--max-slope|15|--min-area|0.01|--min-region-area|0.01|--min-z|-1|--max-z|1"
    OUT ${_cli_out}/o.json CHECK "${_check}|--stones")
  octomap_cli_test(to_terrain_help 0 "${_o2t}|--help" STDOUT "--start-left")
  octomap_cli_test(missing_file 2 "${_o2t}|--in|${_files}/no_such.bt|--out|${_cli_out}/m.json"
    OUT ${_cli_out}/m.json STDERR "no_such.bt: cannot open OctoMap file: No such file")
  octomap_cli_test(truncated 2 "${_o2t}|--in|${_files}/truncated.bt|--out|${_cli_out}/tr.json"
    OUT ${_cli_out}/tr.json STDERR "truncated.bt: truncated octree data")
  octomap_cli_test(corrupted 2 "${_o2t}|--in|${_files}/corrupted.bt|--out|${_cli_out}/c.json"
    OUT ${_cli_out}/c.json STDERR "corrupted.bt: corrupted octree data")
  octomap_cli_test(trailing 2 "${_o2t}|--in|${_files}/trailing.bt|--out|${_cli_out}/tg.json"
    OUT ${_cli_out}/tg.json STDERR "unexpected bytes after the octree data")
  octomap_cli_test(empty 2 "${_o2t}|--in|${_files}/empty.bt|--out|${_cli_out}/e.json"
    OUT ${_cli_out}/e.json STDERR "empty map: the octree has no nodes")
  octomap_cli_test(free_only 2 "${_o2t}|--in|${_files}/free_only.bt|--out|${_cli_out}/f.json"
    OUT ${_cli_out}/f.json STDERR "empty map: the octree has no occupied voxel")
  octomap_cli_test(steep 2 "${_o2t}|--in|${_files}/steep.bt|--out|${_cli_out}/s.json"
    OUT ${_cli_out}/s.json STDERR "no walkable region")
  octomap_cli_test(specks 2 "${_o2t}|--in|${_files}/specks.bt|--out|${_cli_out}/sp.json"
    OUT ${_cli_out}/sp.json STDERR "no walkable region.*min_region_area")
  octomap_cli_test(not_octomap 2 "${_o2t}|--in|${_files}/not_octomap.bt|--out|${_cli_out}/n.json"
    OUT ${_cli_out}/n.json STDERR "not an OctoMap file")
  octomap_cli_test(z_limits_exclude_all 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/z.json|--min-z|5"
    OUT ${_cli_out}/z.json STDERR "empty map: none of the")
  octomap_cli_test(start_off_stones 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/so.json|--start-left|0.25,0|--start-right|-0.02,-0.05|--goal|1.75,-0.75,2.25,0.75"
    OUT ${_cli_out}/so.json STDERR "/start/left: left foot .* is not on any stone")
  octomap_cli_test(start_without_goal 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/sg.json|--start-left|0,0|--start-right|0,0"
    OUT ${_cli_out}/sg.json)
  octomap_cli_test(bad_goal 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/bg.json|--start-left|0,0|--start-right|0,0|--goal|1,1,1,2"
    OUT ${_cli_out}/bg.json STDERR "the rectangle has no area")
  octomap_cli_test(bad_point 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/bp.json|--start-left|0,zero|--start-right|0,0|--goal|1,1,2,2"
    OUT ${_cli_out}/bp.json STDERR "\"zero\" is not a finite number")
  octomap_cli_test(bad_slope 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/bs.json|--max-slope|95"
    OUT ${_cli_out}/bs.json STDERR "max_slope_deg")
  octomap_cli_test(to_terrain_unwritable 2 "${_o2t}|--in|${_files}/valid.bt|--out|${_cli_out}/no_such_dir/u.json"
    OUT ${_cli_out}/no_such_dir/u.json)
  octomap_cli_test(to_octomap_ok 0 "${_t2o}|--terrain|${_files}/valid.json|--out|${_cli_out}/r.bt|--noise|0.003|--seed|1"
    OUT ${_cli_out}/r.bt STDOUT "15 stones.*binary \\(.bt\\).*stone columns.*time: build")
  octomap_cli_test(to_octomap_ot_floor_ok 0 "${_t2o}|--terrain|${_files}/valid.json|--out|${_cli_out}/r.ot|--floor-depth|0.5|--resolution|0.05|--no-free-space"
    OUT ${_cli_out}/r.ot STDOUT "full \\(.ot\\)")
  octomap_cli_test(to_octomap_missing 2 "${_t2o}|--terrain|${_files}/none.json|--out|${_cli_out}/x.bt"
    OUT ${_cli_out}/x.bt STDERR "cannot open terrain file")
  octomap_cli_test(to_octomap_bad_terrain 2 "${_t2o}|--terrain|${CMAKE_CURRENT_SOURCE_DIR}/test/data/nonconvex.json|--out|${_cli_out}/nc.bt"
    OUT ${_cli_out}/nc.bt STDERR "not convex")
  octomap_cli_test(to_octomap_bad_resolution 2 "${_t2o}|--terrain|${_files}/valid.json|--out|${_cli_out}/br.bt|--resolution|0"
    OUT ${_cli_out}/br.bt STDERR "resolution")
  octomap_cli_test(to_octomap_bad_extension 2 "${_t2o}|--terrain|${_files}/valid.json|--out|${_cli_out}/x.txt"
    OUT ${_cli_out}/x.txt STDERR "must end in .bt or .ot")
  octomap_cli_test(to_octomap_unwritable 2 "${_t2o}|--terrain|${_files}/valid.json|--out|${_cli_out}/no_such_dir/x.bt"
    OUT ${_cli_out}/no_such_dir/x.bt)

  include(test/bad_input.cmake)

  # Fuzz targets without libFuzzer: replay the seeds and seeded random mutations of them (see
  # fuzz/replay_main.cc); real fuzzing with clang is fuzz/run_fuzzers.sh (option below).
  foreach(_target octomap_fuzzer terrain_json_fuzzer)
    add_executable(${_target}_replay fuzz/${_target}.cc fuzz/replay_main.cc)
    target_link_libraries(${_target}_replay PRIVATE terrain_io)
  endforeach()
  add_test(NAME octomap_fuzzer_replay
    COMMAND octomap_fuzzer_replay --mutations 3000 --seed 1 ${_files})
  set_tests_properties(octomap_fuzzer_replay PROPERTIES FIXTURES_REQUIRED octomap_files)
  add_test(NAME terrain_json_fuzzer_replay
    COMMAND terrain_json_fuzzer_replay --mutations 20000 --seed 1
      ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
  option(TERRAIN_IO_LIBFUZZER_TEST
    "Add a test that builds the fuzz targets with clang/libFuzzer and runs each for 20 s" OFF)
  find_program(TERRAIN_IO_CLANGXX clang++)
  if(TERRAIN_IO_LIBFUZZER_TEST AND TERRAIN_IO_CLANGXX)
    add_test(NAME terrain_io_libfuzzer
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzers.sh 20 ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
    set_tests_properties(terrain_io_libfuzzer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endif()
endif()
