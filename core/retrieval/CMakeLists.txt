# SPDX-License-Identifier: MIT
add_library(sketchmo_retrieval STATIC retrieval.cc view_fit.cc)
target_include_directories(sketchmo_retrieval PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_retrieval PUBLIC sketchmo_bundle sketchmo_index sketchmo_descriptor
                      PRIVATE sketchmo_sketch sketchmo_projection sketchmo_warnings Eigen3::Eigen)
