# SPDX-License-Identifier: MIT
add_library(sketchmo_descriptor STATIC descriptor.cc)
target_link_libraries(sketchmo_descriptor PUBLIC sketchmo_skeleton PRIVATE sketchmo_warnings)
# No errno from sqrt and no FP traps (we never enable them) let the loops vectorise. Both leave
# every result unchanged, unlike -ffast-math.
target_compile_options(sketchmo_descriptor PRIVATE -fno-math-errno -fno-trapping-math)
