# SPDX-License-Identifier: MIT
sketchmo_add_test(raster_test SOURCES raster_test.cc LIBS sketchmo_raster sketchmo_alloc_counter)
sketchmo_add_test(stick_figure_test SOURCES stick_figure_test.cc
                  LIBS sketchmo_raster sketchmo_alloc_counter)
sketchmo_add_test(raster_scene_test SOURCES scene_test.cc LIBS sketchmo_raster sketchmo_alloc_counter)
