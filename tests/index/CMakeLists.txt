# SPDX-License-Identifier: MIT
sketchmo_add_test(index_test SOURCES index_test.cc LIBS sketchmo_index sketchmo_alloc_counter)
