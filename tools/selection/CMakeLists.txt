# SPDX-License-Identifier: MIT
add_library(sketchmo_selection STATIC laplacian_score.cc)
target_include_directories(sketchmo_selection PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_selection PRIVATE Eigen3::Eigen Threads::Threads sketchmo_warnings)
