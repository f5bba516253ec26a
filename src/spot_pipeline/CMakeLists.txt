cmake_minimum_required(VERSION 3.16)
project(spot_pipeline VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(terrain_io 0.1 REQUIRED)
find_package(footstep_planner 0.1 REQUIRED)
find_package(spot_kinematics 0.1 REQUIRED)
find_package(spot_wbc 0.1 REQUIRED)
find_package(spot_control 0.1 REQUIRED)
find_package(spot_sim 0.1 REQUIRED)
find_package(spot_view 0.1 REQUIRED)   # each run's replay.html
find_package(spot_io 0.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

spot_add_library(spot_pipeline
  src/wbc_to_sim.cc
  src/pair_plan.cc
  src/pipeline.cc)
target_link_libraries(spot_pipeline
  PUBLIC Eigen3::Eigen terrain_io::terrain_io footstep_planner::footstep_planner
         spot_kinematics::spot_kinematics spot_wbc::spot_wbc spot_control::spot_control spot_sim::spot_sim
         spot_io::spot_io
  PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11 spot_view::spot_view)

add_executable(spot_pipeline_cli apps/spot_pipeline.cc)
set_target_properties(spot_pipeline_cli PROPERTIES OUTPUT_NAME spot_pipeline)
target_link_libraries(spot_pipeline_cli PRIVATE spot_pipeline CLI11::CLI11)

if(SPOT_BUILD_BENCHMARKS)
  # The success benchmark on random fields (as spot_sim_fields), either tracker.
  add_executable(spot_pipeline_fields bench/spot_pipeline_fields.cc)
  target_link_libraries(spot_pipeline_fields PRIVATE spot_pipeline CLI11::CLI11)
  install(TARGETS spot_pipeline_fields RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The robustness bench: terrain families x perturbations x trackers (docs/benchmarks_spot_sim.md).
  add_executable(spot_pipeline_robustness bench/spot_pipeline_robustness.cc)
  target_link_libraries(spot_pipeline_robustness PRIVATE spot_pipeline CLI11::CLI11)
  install(TARGETS spot_pipeline_robustness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The gait tracker's success benchmark on random fields, without the WBC (docs/benchmarks_spot_sim.md):
  # here and not in spot_sim because it plans with footstep_planner.
  add_executable(spot_sim_fields bench/spot_sim_fields.cc)
  target_link_libraries(spot_sim_fields PRIVATE spot_pipeline CLI11::CLI11)
  install(TARGETS spot_sim_fields RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_pipeline)
spot_install_package(TARGETS spot_pipeline spot_pipeline_cli
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" "terrain_io 0.1" "footstep_planner 0.1"
               "spot_kinematics 0.1" "spot_wbc 0.1" "spot_control 0.1" "spot_sim 0.1" "spot_io 0.1")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_pipeline_test
    SOURCES test/wbc_to_sim_test.cc test/pipeline_test.cc test/crawl_reference_test.cc
            test/course_test.cc
    LIBS spot_pipeline nlohmann_json::nlohmann_json)
  target_compile_definitions(spot_pipeline_test PRIVATE
    SPOT_PIPELINE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/test_out")
  # The replay of real pipeline runs in headless Debian Chromium (spot_view's browser check,
  # share/spot_view/browser/replay_check.mjs): the default terrain (Spot arrives, 80 s) and
  # the small grid (Spot falls at about 2.9 s).
  find_program(SPOT_PIPELINE_NODE node REQUIRED)
  find_program(SPOT_PIPELINE_CHROMIUM NAMES chromium chromium-browser)
  if(NOT SPOT_PIPELINE_CHROMIUM)
    set(SPOT_PIPELINE_CHROMIUM /usr/bin/chromium)  # the test then fails and says so
  endif()
  get_filename_component(_spot_view_share "${spot_view_DIR}/../../../share/spot_view" ABSOLUTE)
  foreach(_run default small_grid)
    set(_dir ${CMAKE_CURRENT_BINARY_DIR}/test_out/replay_${_run})
    set(_terrain "")
    if(_run STREQUAL "small_grid")
      set(_terrain "--terrain ${CMAKE_CURRENT_SOURCE_DIR}/test/data/small_grid.json")
    endif()
    # exit 0 (arrived) or 3 (a stage failed: here Spot fell); the check reads the outcome
    add_test(NAME spot_pipeline_replay_${_run}_run
      COMMAND bash -c "rm -rf '${_dir}' && '$<TARGET_FILE:spot_pipeline_cli>' ${_terrain} --out '${_dir}' --quiet; rc=$?; test $rc -eq 0 -o $rc -eq 3 && test -s '${_dir}/replay.html'")
    set_tests_properties(spot_pipeline_replay_${_run}_run PROPERTIES
      FIXTURES_SETUP spot_pipeline_replay_${_run} TIMEOUT 120)
    add_test(NAME spot_pipeline_replay_${_run}_browser
      COMMAND ${SPOT_PIPELINE_NODE} ${_spot_view_share}/browser/replay_check.mjs
              --chromium ${SPOT_PIPELINE_CHROMIUM} --run ${_dir} --shots ${_dir}/shots)
    set_tests_properties(spot_pipeline_replay_${_run}_browser PROPERTIES
      FIXTURES_REQUIRED spot_pipeline_replay_${_run} TIMEOUT 120 RUN_SERIAL TRUE LABELS browser)
  endforeach()
  # The output folder as one unit: lock, kill -9 mid-run, .prev (test/run_folder_cli.sh).
  add_test(NAME spot_pipeline_cli_run_folder
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/run_folder_cli.sh $<TARGET_FILE:spot_pipeline_cli>
            ${CMAKE_CURRENT_SOURCE_DIR}/test/data/unreachable_terrain.json
            ${CMAKE_CURRENT_BINARY_DIR}/test_out/cli_run_folder)
  set_tests_properties(spot_pipeline_cli_run_folder PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "PASSED")
  include(test/bad_input.cmake)
endif()
