# SPDX-License-Identifier: MIT
sketchmo_add_test(retrieval_test SOURCES retrieval_test.cc
                  LIBS sketchmo_retrieval sketchmo_projection sketchmo_sketch
                       sketchmo_alloc_counter)
