# SPDX-License-Identifier: MIT
sketchmo_add_test(laplacian_score_test SOURCES laplacian_score_test.cc
                  LIBS sketchmo_selection Eigen3::Eigen)
