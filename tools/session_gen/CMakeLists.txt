# SPDX-License-Identifier: MIT
# sketchmo-session-gen: the kiosk's scripted pen sessions (tests/data/sessions/).
sketchmo_add_library(sketchmo_session_gen SOURCES pen_script.cc PUBLIC sketchmo_pen_session)
sketchmo_add_program(sketchmo-session-gen SOURCES session_gen_main.cc
                     LIBS sketchmo_session_gen sketchmo_bundle sketchmo_projection
                          CLI11::CLI11 nlohmann_json::nlohmann_json)
