# SPDX-License-Identifier: MIT
# sketchmo_add_test(NAME SOURCES src... LIBS lib... [PROPERTIES prop value...]): one GoogleTest
# program under ctest, each test case registered on its own so ctest reports them one by one;
# PROPERTIES (e.g. FIXTURES_REQUIRED name) are set on every case.
include(GoogleTest)
function(sketchmo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main sketchmo_warnings)
  target_include_directories(${name} PRIVATE ${SKETCHMO_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}")
  if(ARG_PROPERTIES)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES ${ARG_PROPERTIES})
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
