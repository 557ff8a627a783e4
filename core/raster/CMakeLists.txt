# SPDX-License-Identifier: MIT
add_library(sketchmo_raster STATIC raster.cc stick_figure.cc)
target_include_directories(sketchmo_raster PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_raster PUBLIC sketchmo_skeleton PRIVATE sketchmo_warnings)
# The per-pixel loops use sqrt and float selects; without errno and FP-trap semantics (unused
# here) GCC can vectorise them. Only this library's own sources get these flags.
target_compile_options(sketchmo_raster PRIVATE -fno-math-errno -fno-trapping-math)
