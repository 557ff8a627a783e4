# SPDX-License-Identifier: MIT
add_library(sketchmo_index STATIC posture_index.cc)
target_include_directories(sketchmo_index PUBLIC ${SKETCHMO_SOURCE_DIR})
target_include_directories(sketchmo_index SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(sketchmo_index PRIVATE sketchmo_warnings)
