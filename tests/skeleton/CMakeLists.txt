# SPDX-License-Identifier: MIT
sketchmo_add_test(skeleton_test SOURCES skeleton_test.cc LIBS sketchmo_skeleton)
