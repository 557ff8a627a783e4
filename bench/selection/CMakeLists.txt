# SPDX-License-Identifier: MIT
add_executable(bench_selection bench_selection.cc)
target_link_libraries(bench_selection PRIVATE sketchmo_selection benchmark::benchmark
                      sketchmo_warnings)
