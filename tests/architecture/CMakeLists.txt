# SPDX-License-Identifier: MIT
# The floors (docs/ARCHITECTURE.md): the tree's includes point one way, and the check that says
# so fails on a planted wrong-way include.
add_test(NAME architecture_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${SKETCHMO_SOURCE_DIR}
                 -P ${SKETCHMO_SOURCE_DIR}/cmake/check_includes.cmake)
add_test(NAME architecture_planted_include
         COMMAND ${CMAKE_COMMAND} -DCHECKER=${SKETCHMO_SOURCE_DIR}/cmake/check_includes.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/planted
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/planted_include.cmake)
