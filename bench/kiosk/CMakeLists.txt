# SPDX-License-Identifier: MIT
add_executable(bench_kiosk bench_kiosk.cc)
target_link_libraries(bench_kiosk PRIVATE sketchmo_kiosk_sdl benchmark::benchmark sketchmo_warnings)
target_compile_definitions(bench_kiosk PRIVATE SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}")
