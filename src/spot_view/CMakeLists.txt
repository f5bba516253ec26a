cmake_minimum_required(VERSION 3.16)
project(spot_view VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(spot_io 0.1 REQUIRED)
find_package(terrain_io 0.1 REQUIRED)
find_package(spot_kinematics 0.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)

# ---- the viewer bundle: npm ci from the committed package-lock.json into the build folder
# (never the source tree), then esbuild bundles web/src/main.js into one script.
find_program(SPOT_VIEW_NODE node REQUIRED)
find_program(SPOT_VIEW_NPM npm REQUIRED)
set(_web ${CMAKE_CURRENT_BINARY_DIR}/web)
set(_npm_stamp ${_web}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${_npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_web}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json ${_web}/
  # --ignore-scripts: esbuild's postinstall only re-checks its binary (the platform package
  # @esbuild/linux-x64 has it); npm 9 and 11 then install the same tree. npm_ci.sh says how
  # a registry certificate this machine cannot verify is handled.
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/web/npm_ci.sh ${_web} ${SPOT_VIEW_NPM}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/npm_ci.sh
  COMMENT "spot_view: npm ci (three, urdf-loader, esbuild, playwright-core from package-lock.json)"
  VERBATIM)
file(GLOB _web_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*.js)
set(_bundle ${CMAKE_CURRENT_BINARY_DIR}/spot_view.js)
add_custom_command(
  OUTPUT ${_bundle}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${_web}/node_modules
          ${SPOT_VIEW_NODE} ${_web}/node_modules/esbuild/bin/esbuild
          ${CMAKE_CURRENT_SOURCE_DIR}/web/src/main.js --bundle --minify --format=iife
          --target=es2020 --legal-comments=eof --log-level=warning --outfile=${_bundle}
  DEPENDS ${_npm_stamp} ${_web_sources}
  COMMENT "spot_view: esbuild -> spot_view.js"
  VERBATIM)
add_custom_target(spot_view_bundle ALL DEPENDS ${_bundle})

spot_add_library(spot_view src/replay.cc src/base64.cc)
target_link_libraries(spot_view
  PUBLIC spot_io::spot_io
  PRIVATE terrain_io::terrain_io spot_kinematics::spot_kinematics nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(spot_view PRIVATE
  SPOT_VIEW_INSTALL_BUNDLE="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/spot_view/spot_view.js"
  SPOT_VIEW_BUILD_BUNDLE="${_bundle}")
add_dependencies(spot_view spot_view_bundle)

add_executable(spot_view_cli apps/spot_view.cc)
set_target_properties(spot_view_cli PROPERTIES OUTPUT_NAME spot_view)
target_link_libraries(spot_view_cli PRIVATE spot_view CLI11::CLI11)

install(FILES ${_bundle} README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_view)
# The browser check and the bench (node scripts driving Debian's Chromium with playwright-core),
# with the one npm package they need, for the tests of the packages above (spot_pipeline).
install(FILES web/test/replay_check.mjs web/test/chromium.mjs web/bench/replay_bench.mjs
  DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_view/browser)
install(DIRECTORY ${_web}/node_modules/playwright-core
  DESTINATION ${CMAKE_INSTALL_DATADIR}/spot_view/browser/node_modules)
spot_install_package(TARGETS spot_view spot_view_cli DEPENDENCIES "spot_io 0.1")

if(BUILD_TESTING)
  enable_testing()
  find_program(SPOT_VIEW_CHROMIUM NAMES chromium chromium-browser)
  if(NOT SPOT_VIEW_CHROMIUM)
    set(SPOT_VIEW_CHROMIUM /usr/bin/chromium)  # the browser tests then fail and say so
  endif()
  spot_add_gtest(spot_view_test SOURCES test/replay_test.cc test/base64_test.cc
    LIBS spot_view nlohmann_json::nlohmann_json ZLIB::ZLIB)
  target_include_directories(spot_view_test PRIVATE src)
  target_sources(spot_view_test PRIVATE src/base64.cc)
  target_compile_definitions(spot_view_test PRIVATE
    SPOT_VIEW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    SPOT_VIEW_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/test_out")
  include(test/cli_cases.cmake)
  include(test/browser_tests.cmake)
endif()
