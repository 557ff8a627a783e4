# SPDX-License-Identifier: MIT
sketchmo_add_library(sketchmo_descriptor SOURCES descriptor.cc PUBLIC sketchmo_skeleton)
# No errno from sqrt and no FP traps (we never enable them) let the loops vectorise. Both leave
# every result unchanged, unlike -ffast-math.
target_compile_options(sketchmo_descriptor PRIVATE -fno-math-errno -fno-trapping-math)
