# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_bundle SOURCES bundle.cc
                     PUBLIC sketchmo_descriptor sketchmo_skeleton sketchmo_result
                     PRIVATE sketchmo_projection SQLite::SQLite3)
