# SPDX-License-Identifier: MIT
# The include side of the floors (docs/ARCHITECTURE.md, cmake/SketchmoModules.cmake):
#   cmake -DROOT=DIR -P cmake/check_includes.cmake
# scans the C++ sources under DIR's floors and fails, naming file and line, on
# - a project include ("floor/...") of a floor the file's own floor may not stand on;
# - SDL or libevdev outside firmware_app/ (the core and the tools never touch the front end);
# - systemd (sd_notify) outside firmware_app/service/ (headless runs and tests need no systemd).
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED ROOT)
  message(FATAL_ERROR "check_includes: pass -DROOT=<repository root>")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/SketchmoModules.cmake)

set(_floors core formats tools firmware_app)
set(_violations 0)
foreach(_floor IN LISTS _floors)
  file(GLOB_RECURSE _files RELATIVE ${ROOT} ${ROOT}/${_floor}/*.h ${ROOT}/${_floor}/*.cc
       ${ROOT}/${_floor}/*.hpp ${ROOT}/${_floor}/*.cpp)
  list(SORT _files)
  foreach(_file IN LISTS _files)
    file(STRINGS ${ROOT}/${_file} _lines)
    set(_n 0)
    foreach(_line IN LISTS _lines)
      math(EXPR _n "${_n} + 1")
      if(NOT _line MATCHES "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
        continue()
      endif()
      set(_inc ${CMAKE_MATCH_1})
      string(REGEX REPLACE "/.*" "" _top "${_inc}")
      if(_top IN_LIST _floors AND NOT _top IN_LIST SKETCHMO_FLOORS_${_floor})
        message(SEND_ERROR "${_file}:${_n}: includes ${_inc}: ${_floor}/ may stand only on "
                           "${SKETCHMO_FLOORS_${_floor}}")
        math(EXPR _violations "${_violations} + 1")
      endif()
      if(NOT _floor STREQUAL "firmware_app" AND _inc MATCHES "^(SDL2?/|SDL\\.h|libevdev)")
        message(SEND_ERROR "${_file}:${_n}: includes ${_inc}: only firmware_app/ may use SDL "
                           "or libevdev")
        math(EXPR _violations "${_violations} + 1")
      endif()
      if(NOT _file MATCHES "^firmware_app/service/" AND _inc MATCHES "^systemd/")
        message(SEND_ERROR "${_file}:${_n}: includes ${_inc}: only firmware_app/service/ may "
                           "use libsystemd")
        math(EXPR _violations "${_violations} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()
if(_violations GREATER 0)
  message(FATAL_ERROR "check_includes: ${_violations} wrong-way include(s)")
endif()
message(STATUS "check_includes: every include points down a floor")
