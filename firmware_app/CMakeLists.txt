# SPDX-License-Identifier: MIT
# The kiosk. Only this folder includes SDL or libevdev, and only sdl/ and evdev/ link them, so
# the flow, the pen pipeline and headless replay build and run without a front end.
# flow/: the screen state machine (pure logic); pen/: raw evdev events -> flow pointer calls;
# messages/: the visitor-facing text per language; render/: screens into an RGBA canvas; app/: engine, headless replay, report, PNG;
# sdl/: presenter, fonts, live loop; evdev/: the libevdev pen source; service/: sd_notify to
# systemd (libsystemd when found), behind app/heartbeat.h's seam.
sketchmo_add_library(sketchmo_kiosk_messages SOURCES messages/messages.cc
                     PUBLIC sketchmo_retrieval sketchmo_sketch)
sketchmo_add_library(sketchmo_kiosk_flow SOURCES flow/layout.cc flow/flow.cc flow/lessons.cc
                     PUBLIC sketchmo_retrieval sketchmo_sketch sketchmo_bundle
                            sketchmo_kiosk_messages
                     PRIVATE sketchmo_projection)
sketchmo_add_library(sketchmo_kiosk_pen SOURCES pen/axis_map.cc pen/pen_input.cc
                     PUBLIC sketchmo_kiosk_flow sketchmo_input)
sketchmo_add_library(sketchmo_kiosk_render SOURCES render/screens.cc render/text_fit.cc
                     PUBLIC sketchmo_kiosk_flow sketchmo_raster PRIVATE sketchmo_projection)
sketchmo_add_library(sketchmo_kiosk_app
                     SOURCES app/engine_retriever.cc app/image.cc app/kiosk_core.cc app/report.cc
                             app/frame.cc app/headless.cc app/heartbeat.cc
                     PUBLIC sketchmo_kiosk_render sketchmo_kiosk_pen sketchmo_pen_session
                            nlohmann_json::nlohmann_json
                     PRIVATE ZLIB::ZLIB)
sketchmo_add_library(sketchmo_kiosk_evdev SOURCES evdev/evdev_source.cc
                     PUBLIC sketchmo_pen_session sketchmo_input PRIVATE PkgConfig::LIBEVDEV)
if(LIBSYSTEMD_FOUND)
  sketchmo_add_library(sketchmo_kiosk_service SOURCES service/notify_systemd.cc
                       PRIVATE PkgConfig::LIBSYSTEMD)
else()
  sketchmo_add_library(sketchmo_kiosk_service SOURCES service/notify_none.cc)
endif()
sketchmo_add_library(sketchmo_kiosk_sdl SOURCES sdl/ttf_text.cc sdl/presenter.cc sdl/live.cc
                     PUBLIC sketchmo_kiosk_app sketchmo_kiosk_evdev
                     PRIVATE SDL2::SDL2 SDL2_ttf::SDL2_ttf sketchmo_file_io
                             sketchmo_kiosk_service)
sketchmo_add_program(sketchmo-kiosk SOURCES main.cc LIBS sketchmo_kiosk_sdl CLI11::CLI11)
