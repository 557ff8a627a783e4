# SPDX-License-Identifier: MIT
# The bundle loader's cost with and without the content hash check (core/bundle/FORMAT.md).
add_executable(bench_bundle_load bench_bundle_load.cc)
target_link_libraries(bench_bundle_load PRIVATE sketchmo_bundle CLI11::CLI11 sketchmo_warnings)
target_include_directories(bench_bundle_load PRIVATE ${SKETCHMO_SOURCE_DIR})
