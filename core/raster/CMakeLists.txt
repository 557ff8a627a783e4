# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_raster SOURCES raster.cc stick_figure.cc scene.cc PUBLIC sketchmo_skeleton)
# The per-pixel loops use sqrt and float selects; without errno and FP-trap semantics (unused
# here) GCC can vectorise them. Only this library's own sources get these flags.
target_compile_options(sketchmo_raster PRIVATE -fno-math-errno -fno-trapping-math)
