# SPDX-License-Identifier: MIT
add_library(sketchmo_bundle STATIC bundle.cc)
target_link_libraries(sketchmo_bundle PUBLIC sketchmo_descriptor sketchmo_skeleton
                      PRIVATE SQLite::SQLite3 sketchmo_warnings)
