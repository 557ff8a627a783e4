# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_selection SOURCES laplacian_score.cc
                     PUBLIC sketchmo_result PRIVATE sketchmo_parallel Eigen3::Eigen)
