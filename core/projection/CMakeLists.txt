# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_projection SOURCES projection.cc PUBLIC sketchmo_skeleton)
