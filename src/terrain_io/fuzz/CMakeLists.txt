# Stand-alone libFuzzer build of the terrain_io readers (clang only; run_fuzzers.sh drives it).
# Not part of the colcon/gcc build: terrain_io's sources are compiled here again with
#   -fsanitize=fuzzer-no-link,address,undefined
# and every fuzz target is linked with -fsanitize=fuzzer.
cmake_minimum_required(VERSION 3.16)
project(terrain_io_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "terrain_io fuzzing needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(octomap REQUIRED)
find_package(Boost 1.71 REQUIRED)

set(_pkg ${CMAKE_CURRENT_SOURCE_DIR}/..)
# terrain_io reads and writes files through spot_io (the workspace's one reader/writer): its
# sources are compiled in here too, from the source tree beside terrain_io.
set(_spot_io ${_pkg}/../spot_io)
file(GLOB _sources ${_pkg}/src/*.cc ${_spot_io}/src/*.cc)
set(_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(terrain_io_fuzzing STATIC ${_sources})
target_include_directories(terrain_io_fuzzing PUBLIC ${_pkg}/include ${_spot_io}/include)
target_link_libraries(terrain_io_fuzzing PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json octomap Boost::headers)
target_compile_options(terrain_io_fuzzing PRIVATE -fsanitize=fuzzer-no-link ${_san})
target_link_options(terrain_io_fuzzing PUBLIC ${_san})
target_link_libraries(terrain_io_fuzzing PUBLIC octomap)

foreach(_target octomap_fuzzer terrain_json_fuzzer)
  add_executable(${_target} ${CMAKE_CURRENT_SOURCE_DIR}/${_target}.cc)
  target_compile_options(${_target} PRIVATE -fsanitize=fuzzer ${_san})
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${_target} PRIVATE terrain_io_fuzzing)
endforeach()

# The seed corpus generator (no fuzzer main).
add_executable(make_octomap_test_files ${_pkg}/test/make_octomap_test_files.cc
  ${_pkg}/test/octomap_test_utilities.cc)
target_compile_options(make_octomap_test_files PRIVATE ${_san})
target_link_libraries(make_octomap_test_files PRIVATE terrain_io_fuzzing octomap)
