# SPDX-License-Identifier: MIT
add_library(sketchmo_descriptor STATIC descriptor.cc)
target_link_libraries(sketchmo_descriptor PUBLIC sketchmo_skeleton PRIVATE sketchmo_warnings)
