# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_retrieval SOURCES retrieval.cc view_fit.cc consensus.cc partial.cc
                     PUBLIC sketchmo_bundle sketchmo_index sketchmo_descriptor
                     PRIVATE sketchmo_sketch sketchmo_projection Eigen3::Eigen)
