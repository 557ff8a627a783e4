# SPDX-License-Identifier: MIT
add_executable(bench_query bench_query.cc)
target_link_libraries(bench_query PRIVATE sketchmo_retrieval sketchmo_projection sketchmo_bundle
                      CLI11::CLI11 sketchmo_warnings)
target_include_directories(bench_query PRIVATE ${SKETCHMO_SOURCE_DIR})
