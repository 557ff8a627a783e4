# SPDX-License-Identifier: MIT
add_library(sketchmo_builder STATIC build_bundle.cc bundle_writer.cc categories.cc keyposes.cc)
target_include_directories(sketchmo_builder PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_builder
                      PUBLIC sketchmo_descriptor sketchmo_skeleton
                      PRIVATE sketchmo_bundle sketchmo_projection sketchmo_mocap sketchmo_selection
                              SQLite::SQLite3 Threads::Threads sketchmo_warnings)

add_executable(sketchmo-build sketchmo_build_main.cc)
target_link_libraries(sketchmo-build PRIVATE sketchmo_builder CLI11::CLI11 sketchmo_warnings)

add_executable(sketchmo-inspect sketchmo_inspect_main.cc)
target_link_libraries(sketchmo-inspect PRIVATE sketchmo_bundle SQLite::SQLite3 CLI11::CLI11
                      sketchmo_warnings)
