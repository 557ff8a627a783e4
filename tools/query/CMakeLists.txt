# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_query_json SOURCES query_json.cc line_reader.cc
                     PUBLIC sketchmo_retrieval sketchmo_sketch nlohmann_json::nlohmann_json
                     PRIVATE sketchmo_projection)
# Query by example: a frame of a motion file as the posture (QUERY.md).
sketchmo_add_library(sketchmo_pose_query SOURCES pose_query.cc
                     PUBLIC sketchmo_mocap sketchmo_result nlohmann_json::nlohmann_json
                     PRIVATE sketchmo_projection sketchmo_file_io)
sketchmo_add_program(sketchmo-query SOURCES sketchmo_query_main.cc
                     LIBS sketchmo_query_json sketchmo_pose_query sketchmo_file_io CLI11::CLI11)
