# SPDX-License-Identifier: MIT
# The kiosk. Only this folder includes SDL or libevdev.
# flow/: the screen state machine (pure logic), render/: screens into an RGBA canvas,
# app/: pen pipeline, headless replay, report, PNG; sdl/: presenter, fonts, live loop;
# evdev/: the libevdev pen source.
add_library(sketchmo_kiosk_flow STATIC flow/layout.cc flow/flow.cc flow/axis_map.cc)
target_include_directories(sketchmo_kiosk_flow PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_kiosk_flow PUBLIC sketchmo_retrieval sketchmo_sketch sketchmo_bundle
                      sketchmo_input sketchmo_projection PRIVATE sketchmo_warnings)

add_library(sketchmo_kiosk_render STATIC render/screens.cc)
target_link_libraries(sketchmo_kiosk_render PUBLIC sketchmo_kiosk_flow sketchmo_raster
                      PRIVATE sketchmo_warnings)

add_library(sketchmo_kiosk_app STATIC app/pen_input.cc app/image.cc app/kiosk_core.cc
            app/report.cc app/frame.cc app/headless.cc sdl/ttf_text.cc)
target_link_libraries(sketchmo_kiosk_app PUBLIC sketchmo_kiosk_render sketchmo_pen_session
                      nlohmann_json::nlohmann_json SDL2::SDL2 SDL2_ttf::SDL2_ttf ZLIB::ZLIB
                      PRIVATE sketchmo_warnings)

add_library(sketchmo_kiosk_live STATIC evdev/evdev_source.cc sdl/presenter.cc sdl/live.cc)
target_link_libraries(sketchmo_kiosk_live PUBLIC sketchmo_kiosk_app PkgConfig::LIBEVDEV
                      PRIVATE sketchmo_warnings)

add_executable(sketchmo-kiosk main.cc)
target_link_libraries(sketchmo-kiosk PRIVATE sketchmo_kiosk_live CLI11::CLI11 sketchmo_warnings)
