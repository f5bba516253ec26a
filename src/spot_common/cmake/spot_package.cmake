# Shared settings for every spot-gcs package.
#
# spot_package()
#   C++17 without extensions, Release by default, position-independent code, warnings
#   (-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor; -Werror with SPOT_WARNINGS_AS_ERRORS=ON),
#   optional sanitizers (SPOT_SANITIZE=address;undefined), RPATH so installed programs find the
#   workspace's shared libraries without LD_LIBRARY_PATH.
#
# spot_install_package(TARGETS t... [DEPENDENCIES "Eigen3 3.3 NO_MODULE" "gcs_core" ...])
#   Installs the targets, include/<project>/, package.xml and an exported, namespaced
#   <project>::<target> CMake config with a version file (version from project()).
include_guard(GLOBAL)
set(SPOT_CLI_CASE_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/spot_cli_case.sh")

macro(spot_package)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  include(GNUInstallDirs)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
  option(SPOT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
  set(SPOT_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options(-Wall -Wextra -Wpedantic -Wshadow
                        "$<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor>")
    if(SPOT_WARNINGS_AS_ERRORS)
      add_compile_options(-Werror)
    endif()
    foreach(_san IN LISTS SPOT_SANITIZE)
      add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer)
      add_link_options(-fsanitize=${_san})
    endforeach()
  endif()
  option(BUILD_TESTING "Build the tests" ON)
  # The benchmarks (bench/; docs/benchmarks*.md). scripts/test_sanitize turns them off: they are
  # no tests, and the Release build of scripts/test builds them.
  option(SPOT_BUILD_BENCHMARKS "Build the benchmarks" ON)
endmacro()

function(spot_install_package)
  cmake_parse_arguments(ARG "" "" "TARGETS;DEPENDENCIES" ${ARGN})
  include(CMakePackageConfigHelpers)
  set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/${PROJECT_NAME})
  install(TARGETS ${ARG_TARGETS} EXPORT ${PROJECT_NAME}Targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include/${PROJECT_NAME})
    install(DIRECTORY include/${PROJECT_NAME} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(EXPORT ${PROJECT_NAME}Targets NAMESPACE ${PROJECT_NAME}:: DESTINATION ${_cmake_dir})
  set(SPOT_FIND_DEPENDENCIES "")
  foreach(_dep IN LISTS ARG_DEPENDENCIES)
    string(APPEND SPOT_FIND_DEPENDENCIES "find_dependency(${_dep})\n")
  endforeach()
  configure_package_config_file(${SPOT_COMMON_PACKAGE_CONFIG_TEMPLATE}
    ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake INSTALL_DESTINATION ${_cmake_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}ConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}ConfigVersion.cmake DESTINATION ${_cmake_dir})
  install(FILES package.xml DESTINATION share/${PROJECT_NAME})
endfunction()

# spot_add_library(name src...): the package's shared library with its public include/ folder
# (build and install interfaces) and C++17 in its usage requirements.
function(spot_add_library name)
  add_library(${name} SHARED ${ARGN})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${name} PUBLIC cxx_std_17)
endfunction()

# spot_add_gtest(name SOURCES a.cc ... LIBS lib...): a GoogleTest executable registered with CTest.
function(spot_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
endfunction()

# spot_add_cli_test(name EXPECT code COMMAND prog args... [STDERR ere] [STDOUT ere]
#                   [ABSENT file...] [KEEP file...] [COPY src dst ...] [TMPFS size] [TIMEOUT s])
#   One case of a command-line tool, run by spot_cli_case.sh: the exact exit code, stderr (and
#   stdout) matching the extended regular expressions, the ABSENT files (outputs) missing
#   afterwards, the KEEP files (pre-existing outputs or inputs; created with known contents if
#   no COPY made them) unchanged, no temporary file left, no sanitizer report; a failing run
#   must say why on stderr. "@DIR@" in any argument is the case's own empty folder
#   (<binary dir>/cli_cases/<name>). TMPFS size: a full disk (a filled tmpfs at @DIR@/full, in
#   a private mount namespace; the case is reported skipped where mount is not permitted).
#   Regular expressions must not contain ';' or unbalanced brackets (CMake lists).
function(spot_add_cli_test name)
  cmake_parse_arguments(ARG "" "EXPECT;STDERR;STDOUT;TMPFS;TIMEOUT" "COMMAND;ABSENT;KEEP;COPY"
    ${ARGN})
  if(NOT DEFINED ARG_EXPECT OR NOT ARG_COMMAND)
    message(FATAL_ERROR "spot_add_cli_test(${name}): EXPECT and COMMAND are required")
  endif()
  set(_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_cases/${name})
  set(_args --dir ${_dir} --expect ${ARG_EXPECT})
  if(DEFINED ARG_STDERR)
    list(APPEND _args --stderr "${ARG_STDERR}")
  endif()
  if(DEFINED ARG_STDOUT)
    list(APPEND _args --stdout "${ARG_STDOUT}")
  endif()
  foreach(_f IN LISTS ARG_ABSENT)
    list(APPEND _args --absent ${_f})
  endforeach()
  foreach(_f IN LISTS ARG_KEEP)
    list(APPEND _args --keep ${_f})
  endforeach()
  list(LENGTH ARG_COPY _n)
  if(_n GREATER 0)
    math(EXPR _last "${_n} - 1")
    foreach(_i RANGE 0 ${_last} 2)
      math(EXPR _j "${_i} + 1")
      list(GET ARG_COPY ${_i} _src)
      list(GET ARG_COPY ${_j} _dst)
      list(APPEND _args --copy ${_src} ${_dst})
    endforeach()
  endif()
  if(DEFINED ARG_TMPFS)
    list(APPEND _args --tmpfs ${ARG_TMPFS})
  endif()
  list(APPEND _args -- ${ARG_COMMAND})
  string(REPLACE "@DIR@" "${_dir}" _args "${_args}")
  add_test(NAME ${name} COMMAND bash ${SPOT_CLI_CASE_SCRIPT} ${_args})
  if(NOT DEFINED ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT ${ARG_TIMEOUT}
    LABELS cli)
endfunction()
