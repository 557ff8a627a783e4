# SPDX-License-Identifier: MIT
add_library(sketchmo_skeleton INTERFACE)
target_include_directories(sketchmo_skeleton INTERFACE ${SKETCHMO_SOURCE_DIR})
