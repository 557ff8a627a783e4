# SPDX-License-Identifier: MIT
add_executable(sketchmo-kiosk main.cc)
target_link_libraries(sketchmo-kiosk PRIVATE SDL2::SDL2 sketchmo_descriptor sketchmo_warnings)
target_include_directories(sketchmo-kiosk PRIVATE ${SKETCHMO_SOURCE_DIR})
