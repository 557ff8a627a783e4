# SPDX-License-Identifier: MIT
sketchmo_add_test(input_pen_state_machine_test SOURCES pen_state_machine_test.cc
                  LIBS sketchmo_input sketchmo_alloc_counter)
sketchmo_add_test(input_pen_session_test SOURCES pen_session_test.cc LIBS sketchmo_pen_session)
sketchmo_add_test(input_recordings_test SOURCES recordings_test.cc LIBS sketchmo_pen_session)
sketchmo_add_test(input_robustness_test SOURCES robustness_test.cc LIBS sketchmo_pen_session)
sketchmo_add_test(input_pen_session_limits_test SOURCES pen_session_limits_test.cc
                  LIBS sketchmo_pen_session)
