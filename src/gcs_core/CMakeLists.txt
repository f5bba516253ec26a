cmake_minimum_required(VERSION 3.16)
project(gcs_core VERSION 0.1.0 LANGUAGES CXX)
find_package(spot_common REQUIRED)
spot_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)

spot_add_library(gcs_core
  src/polytope.cc
  src/bounds.cc
  src/graph_of_convex_sets.cc
  src/lp.cc
  src/perspective_program.cc
  src/rounding.cc
  src/path_search.cc
  src/reach_boxes.cc
  src/restriction.cc
  src/preprocessing.cc
  src/shortest_path.cc)
target_link_libraries(gcs_core PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::CLP PkgConfig::CBC PkgConfig::IPOPT Threads::Threads)

spot_install_package(TARGETS gcs_core DEPENDENCIES "Eigen3 3.3 NO_MODULE")

if(BUILD_TESTING)
  enable_testing()
  spot_add_gtest(gcs_core_test
    SOURCES test/polytope_test.cc test/shortest_path_test.cc test/random_graph_test.cc
      test/deadline_test.cc
    LIBS gcs_core)
endif()
