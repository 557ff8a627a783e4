# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_query_json SOURCES query_json.cc line_reader.cc
                     PUBLIC sketchmo_retrieval sketchmo_sketch nlohmann_json::nlohmann_json
                     PRIVATE sketchmo_projection)
sketchmo_add_program(sketchmo-query SOURCES sketchmo_query_main.cc
                     LIBS sketchmo_query_json sketchmo_file_io CLI11::CLI11)
