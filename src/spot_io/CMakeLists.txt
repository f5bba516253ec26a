cmake_minimum_required(VERSION 3.16)
project(spot_io VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(nlohmann_json 3.2 REQUIRED)

spot_add_library(spot_io src/file.cc src/json.cc src/text.cc src/split_list.cc src/run_folder.cc
  src/option_range.cc src/cpu_time.cc)
# json.h hands out nlohmann::json values: nlohmann_json is part of the interface.
target_link_libraries(spot_io PUBLIC nlohmann_json::nlohmann_json)

spot_install_package(TARGETS spot_io DEPENDENCIES "nlohmann_json 3.2")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(spot_io_test SOURCES test/file_test.cc test/json_test.cc test/text_test.cc
    test/run_folder_test.cc test/option_range_test.cc test/cpu_time_test.cc
    test/stats_test.cc
    LIBS spot_io)
endif()
