# SPDX-License-Identifier: MIT
sketchmo_add_test(sketch_test SOURCES sketch_test.cc LIBS sketchmo_sketch sketchmo_alloc_counter)
