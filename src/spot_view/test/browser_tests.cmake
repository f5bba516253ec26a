# Browser tests: the replay of a real run opened from file:// in Debian's headless Chromium,
# driven by playwright-core (web/test/replay_check.mjs says what is checked). The run is the
# committed real fallen run (test/data/fell_run, see its README); spot_pipeline's tests do the
# same on a fresh pipeline run that arrives.
set(_out ${CMAKE_CURRENT_BINARY_DIR}/browser/fell_run)
add_test(NAME spot_view_browser_fixture_fell
  COMMAND ${CMAKE_COMMAND} -E env
    bash -c "rm -rf '${_out}' && mkdir -p '${_out}' && cp '${CMAKE_CURRENT_SOURCE_DIR}'/test/data/fell_run/*.json '${CMAKE_CURRENT_SOURCE_DIR}'/test/data/fell_run/sim.csv '${_out}'/ && '$<TARGET_FILE:spot_view_cli>' '${_out}'")
set_tests_properties(spot_view_browser_fixture_fell PROPERTIES FIXTURES_SETUP spot_view_fell TIMEOUT 60)
add_test(NAME spot_view_browser_fell_run
  COMMAND ${CMAKE_COMMAND} -E env SPOT_VIEW_NODE_MODULES=${CMAKE_CURRENT_BINARY_DIR}/web/node_modules
    ${SPOT_VIEW_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/test/replay_check.mjs
    --chromium ${SPOT_VIEW_CHROMIUM} --run ${_out} --shots ${_out}/shots)
set_tests_properties(spot_view_browser_fell_run PROPERTIES FIXTURES_REQUIRED spot_view_fell TIMEOUT 120
  RUN_SERIAL TRUE LABELS browser)
# The pure geometry of the support polygon, with node's own test runner.
add_test(NAME spot_view_geometry_js
  COMMAND ${SPOT_VIEW_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/test/geometry.test.mjs)
set_tests_properties(spot_view_geometry_js PROPERTIES TIMEOUT 30)
