# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_query_json SOURCES query_json.cc
                     PUBLIC sketchmo_retrieval nlohmann_json::nlohmann_json
                     PRIVATE sketchmo_sketch sketchmo_projection)
sketchmo_add_program(sketchmo-query SOURCES sketchmo_query_main.cc
                     LIBS sketchmo_query_json CLI11::CLI11)
