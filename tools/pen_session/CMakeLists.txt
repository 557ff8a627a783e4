# SPDX-License-Identifier: MIT
# Recorded pen sessions: evemu and libinput-record readers, evemu writer (tools only: allocates).
add_library(sketchmo_pen_session STATIC session.cc evemu.cc libinput_record.cc yaml_subset.cc)
target_include_directories(sketchmo_pen_session PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_pen_session PUBLIC sketchmo_input PRIVATE sketchmo_warnings)
