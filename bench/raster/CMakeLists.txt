# SPDX-License-Identifier: MIT
add_executable(bench_raster bench_raster.cc)
target_link_libraries(bench_raster PRIVATE sketchmo_raster benchmark::benchmark sketchmo_warnings)
