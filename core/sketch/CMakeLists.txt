# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_sketch SOURCES sketch.cc PUBLIC sketchmo_skeleton)
