# SPDX-License-Identifier: MIT
# sketchmo_add_test(NAME src... LIBS lib...): one GoogleTest program under ctest, each test case
# registered on its own so ctest reports them one by one.
include(GoogleTest)
function(sketchmo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main sketchmo_warnings)
  target_include_directories(${name} PRIVATE ${SKETCHMO_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
