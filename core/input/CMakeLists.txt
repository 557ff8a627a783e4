# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_input SOURCES pen_state_machine.cc stroke_store.cc)
