#SPDX - License - Identifier : MIT
add_library(sketchmo_input STATIC pen_state_machine.cc stroke_store.cc)
    target_include_directories(sketchmo_input PUBLIC ${SKETCHMO_SOURCE_DIR})
        target_link_libraries(sketchmo_input PRIVATE sketchmo_warnings)
