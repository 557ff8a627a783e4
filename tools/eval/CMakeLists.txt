# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_eval SOURCES simulator.cc evaluation.cc report.cc
                     PUBLIC sketchmo_retrieval sketchmo_bundle sketchmo_skeleton
                     PRIVATE sketchmo_sketch sketchmo_projection sketchmo_descriptor)
sketchmo_add_program(sketchmo-eval SOURCES sketchmo_eval_main.cc
                     LIBS sketchmo_eval sketchmo_builder CLI11::CLI11)
