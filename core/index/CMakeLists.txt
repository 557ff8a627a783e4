# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_index SOURCES posture_index.cc PUBLIC sketchmo_result)
target_include_directories(sketchmo_index SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
