# SPDX-License-Identifier: MIT
sketchmo_add_test(file_io_test SOURCES file_io_test.cc LIBS sketchmo_file_io)
