# SPDX-License-Identifier: MIT
sketchmo_add_test(input_pen_state_machine_test SOURCES pen_state_machine_test.cc
                  LIBS sketchmo_input sketchmo_alloc_counter)
