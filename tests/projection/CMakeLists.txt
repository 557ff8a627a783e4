# SPDX-License-Identifier: MIT
sketchmo_add_test(projection_test SOURCES projection_test.cc
                  LIBS sketchmo_projection sketchmo_descriptor)
