# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_builder
                     SOURCES build_bundle.cc bundle_writer.cc categories.cc keyposes.cc titles.cc
                     PUBLIC sketchmo_descriptor sketchmo_skeleton sketchmo_mocap
                     PRIVATE sketchmo_bundle sketchmo_projection sketchmo_file_io
                             sketchmo_retrieval sketchmo_selection sketchmo_parallel
                             SQLite::SQLite3)
sketchmo_add_program(sketchmo-build SOURCES sketchmo_build_main.cc
                     LIBS sketchmo_builder CLI11::CLI11)
sketchmo_add_program(sketchmo-inspect SOURCES sketchmo_inspect_main.cc
                     LIBS sketchmo_bundle sketchmo_retrieval SQLite::SQLite3 CLI11::CLI11)
