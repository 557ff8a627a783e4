# SPDX-License-Identifier: MIT
# Each module lives in its own folder with its own CMakeLists.txt; adding a folder adds the module.
file(GLOB _module_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _module_lists)
foreach(_list IN LISTS _module_lists)
  get_filename_component(_dir ${_list} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()
