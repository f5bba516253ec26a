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
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

spot_add_library(spot_pipeline
  src/wbc_to_sim.cc
  src/pipeline.cc)
target_link_libraries(spot_pipeline
  PUBLIC Eigen3::Eigen terrain_io::terrain_io footstep_planner::footstep_planner
         spot_kinematics::spot_kinematics spot_wbc::spot_wbc spot_control::spot_control spot_sim::spot_sim
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(spot_pipeline_cli apps/spot_pipeline.cc)
set_target_properties(spot_pipeline_cli PROPERTIES OUTPUT_NAME spot_pipeline)
target_link_libraries(spot_pipeline_cli PRIVATE spot_pipeline CLI11::CLI11)

# The success benchmark on random fields (as spot_sim_fields), either tracker.
add_executable(spot_pipeline_fields bench/spot_pipeline_fields.cc)
target_link_libraries(spot_pipeline_fields PRIVATE spot_pipeline CLI11::CLI11)
install(TARGETS spot_pipeline_fields RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The robustness bench: terrain families x perturbations x trackers (docs/benchmarks_spot_sim.md).
add_executable(spot_pipeline_robustness bench/spot_pipeline_robustness.cc)
target_link_libraries(spot_pipeline_robustness PRIVATE spot_pipeline CLI11::CLI11)
install(TARGETS spot_pipeline_robustness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_pipeline)
spot_install_package(TARGETS spot_pipeline spot_pipeline_cli
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" "terrain_io 0.1" "footstep_planner 0.1"
               "spot_kinematics 0.1" "spot_wbc 0.1" "spot_control 0.1" "spot_sim 0.1")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_pipeline_test
    SOURCES test/wbc_to_sim_test.cc test/pipeline_test.cc
    LIBS spot_pipeline nlohmann_json::nlohmann_json)
  target_compile_definitions(spot_pipeline_test PRIVATE
    SPOT_PIPELINE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/test_out")
  # The CLI on bad input: exit 2, the error names the file and JSON path, nothing written.
  foreach(_case bad_terrain missing_terrain bad_tracker bad_plan_shrink)
    add_test(NAME spot_pipeline_cli_${_case}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:spot_pipeline_cli> -DCASE=${_case}
              -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/test/data
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/test_out/cli_${_case}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_bad_input.cmake)
    set_tests_properties(spot_pipeline_cli_${_case} PROPERTIES TIMEOUT 30)
  endforeach()
endif()
