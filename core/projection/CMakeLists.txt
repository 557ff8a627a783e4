# SPDX-License-Identifier: MIT
add_library(sketchmo_projection STATIC projection.cc)
target_link_libraries(sketchmo_projection PUBLIC sketchmo_skeleton PRIVATE sketchmo_warnings)
