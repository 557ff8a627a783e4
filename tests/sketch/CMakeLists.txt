# SPDX-License-Identifier: MIT
sketchmo_add_test(sketch_test SOURCES sketch_test.cc LIBS sketchmo_sketch sketchmo_alloc_counter)
# Natural habits on the shipped corpus, through the evaluation's simulator.
sketchmo_add_test(sketch_habits_test SOURCES habits_test.cc
                  LIBS sketchmo_sketch sketchmo_eval sketchmo_mocap sketchmo_alloc_counter)
