#SPDX - License - Identifier : MIT
add_library(sketchmo_sketch STATIC sketch.cc)
    target_link_libraries(sketchmo_sketch PUBLIC sketchmo_skeleton PRIVATE sketchmo_warnings)
