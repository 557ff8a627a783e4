# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_bundle SOURCES bundle.cc search_index.cc
                     PUBLIC sketchmo_descriptor sketchmo_index sketchmo_skeleton sketchmo_result
                     PRIVATE sketchmo_projection SQLite::SQLite3)
