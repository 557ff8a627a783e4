# SPDX-License-Identifier: MIT
# Safe file access shared by the kiosk and the tools: inputs that must be regular files (never a
# FIFO, a device or a directory), bounded reads, and outputs written to a unique temporary file
# and renamed into place, so an existing output survives any failure.
sketchmo_add_library(sketchmo_file_io
                     SOURCES file_io.cc
                     PUBLIC sketchmo_result)
