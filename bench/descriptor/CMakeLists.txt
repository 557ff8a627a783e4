# SPDX-License-Identifier: MIT
add_executable(bench_descriptor bench_descriptor.cc)
target_link_libraries(bench_descriptor PRIVATE sketchmo_descriptor sketchmo_bundle
                      sketchmo_retrieval sketchmo_sketch benchmark::benchmark sketchmo_warnings)
target_include_directories(bench_descriptor PRIVATE ${SKETCHMO_SOURCE_DIR})
# The bundle the PrepareQuery and selected-dims benchmarks load unless --bundle says otherwise.
target_compile_definitions(bench_descriptor PRIVATE
                           SKETCHMO_DEFAULT_BUNDLE_PATH="${CMAKE_BINARY_DIR}/default.sketchmo")
