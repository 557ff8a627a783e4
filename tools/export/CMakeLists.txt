# SPDX-License-Identifier: MIT
# sketchmo-export: a found clip as BVH, on its source's skeleton or the 12-joint stick skeleton.
# Spec: EXPORT.md.
sketchmo_add_library(sketchmo_export SOURCES clip_export.cc amc_to_bvh.cc
                     PUBLIC sketchmo_skeleton sketchmo_result sketchmo_bundle
                            nlohmann_json::nlohmann_json
                     PRIVATE sketchmo_mocap sketchmo_file_io Eigen3::Eigen)
sketchmo_add_program(sketchmo-export SOURCES sketchmo_export_main.cc
                     LIBS sketchmo_export sketchmo_bundle sketchmo_file_io CLI11::CLI11)
