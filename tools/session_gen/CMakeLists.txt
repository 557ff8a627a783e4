# SPDX-License-Identifier: MIT
# sketchmo-session-gen: the kiosk's scripted pen sessions (tests/data/sessions/).
add_library(sketchmo_session_gen STATIC pen_script.cc)
target_include_directories(sketchmo_session_gen PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_session_gen PUBLIC sketchmo_pen_session PRIVATE sketchmo_warnings)

add_executable(sketchmo-session-gen session_gen_main.cc)
target_link_libraries(sketchmo-session-gen PRIVATE sketchmo_session_gen sketchmo_bundle
                      sketchmo_projection CLI11::CLI11 nlohmann_json::nlohmann_json
                      sketchmo_warnings)
