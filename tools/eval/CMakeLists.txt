# SPDX-License-Identifier: MIT
add_library(sketchmo_eval STATIC simulator.cc evaluation.cc report.cc)
target_include_directories(sketchmo_eval PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_eval PUBLIC sketchmo_retrieval sketchmo_bundle sketchmo_skeleton
                      PRIVATE sketchmo_sketch sketchmo_projection sketchmo_descriptor
                              sketchmo_warnings)

add_executable(sketchmo-eval sketchmo_eval_main.cc)
target_link_libraries(sketchmo-eval PRIVATE sketchmo_eval sketchmo_builder CLI11::CLI11
                      sketchmo_warnings)
