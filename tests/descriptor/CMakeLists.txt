# SPDX-License-Identifier: MIT
sketchmo_add_test(descriptor_test SOURCES descriptor_test.cc
                  LIBS sketchmo_descriptor sketchmo_alloc_counter)
