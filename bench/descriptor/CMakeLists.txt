# SPDX-License-Identifier: MIT
add_executable(bench_descriptor bench_descriptor.cc)
target_link_libraries(bench_descriptor PRIVATE sketchmo_descriptor benchmark::benchmark
                      sketchmo_warnings)
