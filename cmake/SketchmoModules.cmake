# SPDX-License-Identifier: MIT
# The project's floors (docs/ARCHITECTURE.md) and the helpers every module folder uses.
#
# A library's floor is the top-level folder it lives in. A floor may link only the floors below
# it, so the kiosk never needs the builder or the evaluation to compile:
#   core          -> core
#   formats       -> core, formats
#   tools         -> core, formats, tools
#   firmware_app  -> core, formats, firmware_app
# tests/ and bench/ stand on everything. sketchmo_check_floors() enforces the link side at
# configure time; cmake/check_includes.cmake enforces the include side (a ctest test).

set(SKETCHMO_FLOORS_core core)
set(SKETCHMO_FLOORS_formats core formats)
set(SKETCHMO_FLOORS_tools core formats tools)
set(SKETCHMO_FLOORS_firmware_app core formats firmware_app)

# sketchmo_add_modules(): add_subdirectory() for every folder below this one that has a
# CMakeLists.txt, in sorted order; adding a folder adds the module.
macro(sketchmo_add_modules)
  file(GLOB _sketchmo_module_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
  list(SORT _sketchmo_module_lists)
  foreach(_sketchmo_list IN LISTS _sketchmo_module_lists)
    get_filename_component(_sketchmo_dir ${_sketchmo_list} DIRECTORY)
    add_subdirectory(${_sketchmo_dir})
  endforeach()
endmacro()

# The floor of the folder being configured: its first path component below the source root.
function(_sketchmo_floor_of_current_dir out)
  file(RELATIVE_PATH _rel ${SKETCHMO_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  string(REGEX REPLACE "/.*" "" _floor "${_rel}")
  set(${out} ${_floor} PARENT_SCOPE)
endfunction()

# sketchmo_add_library(NAME [SOURCES src...] [PUBLIC lib...] [PRIVATE lib...]): a static
# library (an INTERFACE library when it has no sources) that sees the repository root as its
# include root, gets the project's warnings, and is registered on its folder's floor.
function(sketchmo_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  _sketchmo_floor_of_current_dir(floor)
  if(NOT DEFINED SKETCHMO_FLOORS_${floor})
    message(FATAL_ERROR "sketchmo_add_library(${name}): ${floor}/ is not a floor")
  endif()
  if(ARG_SOURCES)
    add_library(${name} STATIC ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC ${SKETCHMO_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} sketchmo_warnings)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${SKETCHMO_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC})
  endif()
  set_property(GLOBAL APPEND PROPERTY SKETCHMO_LIBRARIES ${name})
  set_property(GLOBAL PROPERTY SKETCHMO_FLOOR_${name} ${floor})
  set_property(GLOBAL PROPERTY SKETCHMO_DEPS_${name} ${ARG_PUBLIC} ${ARG_PRIVATE})
endfunction()

# sketchmo_add_program(NAME SOURCES src... [LIBS lib...]): an executable on its folder's floor,
# checked like a library.
function(sketchmo_add_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  _sketchmo_floor_of_current_dir(floor)
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${SKETCHMO_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} sketchmo_warnings)
  set_property(GLOBAL APPEND PROPERTY SKETCHMO_LIBRARIES ${name})
  set_property(GLOBAL PROPERTY SKETCHMO_FLOOR_${name} ${floor})
  set_property(GLOBAL PROPERTY SKETCHMO_DEPS_${name} ${ARG_LIBS})
endfunction()

# Fails the configure step when a registered target links a sketchmo target of a floor it may
# not stand on. Third-party targets (SDL2::SDL2, ...) are not floors and pass.
function(sketchmo_check_floors)
  get_property(_targets GLOBAL PROPERTY SKETCHMO_LIBRARIES)
  foreach(_t IN LISTS _targets)
    get_property(_floor GLOBAL PROPERTY SKETCHMO_FLOOR_${_t})
    get_property(_deps GLOBAL PROPERTY SKETCHMO_DEPS_${_t})
    foreach(_d IN LISTS _deps)
      get_property(_dep_floor GLOBAL PROPERTY SKETCHMO_FLOOR_${_d})
      if(_dep_floor AND NOT _dep_floor IN_LIST SKETCHMO_FLOORS_${_floor})
        message(FATAL_ERROR "${_t} (${_floor}/) links ${_d} (${_dep_floor}/): ${_floor}/ may "
                            "stand only on ${SKETCHMO_FLOORS_${_floor}} (docs/ARCHITECTURE.md)")
      endif()
    endforeach()
  endforeach()
endfunction()
