# SPDX-License-Identifier: MIT
add_library(sketchmo_raster STATIC raster.cc stick_figure.cc)
target_include_directories(sketchmo_raster PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_raster PUBLIC sketchmo_skeleton PRIVATE sketchmo_warnings)
