# SPDX-License-Identifier: MIT
# Recorded pen sessions: evemu and libinput-record readers, evemu writer. Shared by the kiosk
# (headless replay, --record-dir) and the tools; allocates, so it is not in core/.
sketchmo_add_library(sketchmo_pen_session
                     SOURCES session.cc evemu.cc libinput_record.cc yaml_subset.cc
                     PUBLIC sketchmo_input sketchmo_result sketchmo_file_io)
