# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_selection SOURCES laplacian_score.cc
                     PRIVATE Eigen3::Eigen Threads::Threads)
