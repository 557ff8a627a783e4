# SPDX-License-Identifier: MIT
# The kiosk: screen flow unit tests (no bundle), and headless replays on a bundle built from
# the shipped corpus by a ctest fixture.
sketchmo_add_test(kiosk_flow_test SOURCES flow_test.cc
                  LIBS sketchmo_kiosk_pen sketchmo_session_gen)
sketchmo_add_test(kiosk_image_test SOURCES image_test.cc LIBS sketchmo_kiosk_app)
sketchmo_add_test(kiosk_evdev_test SOURCES evdev_test.cc LIBS sketchmo_kiosk_evdev PkgConfig::LIBEVDEV)

set(_kiosk_bundle ${CMAKE_CURRENT_BINARY_DIR}/kiosk_test.sketchmo)
add_test(NAME kiosk_make_test_bundle
         COMMAND sketchmo-build ${SKETCHMO_SOURCE_DIR}/assets/cmu --out ${_kiosk_bundle} -q)
set_tests_properties(kiosk_make_test_bundle PROPERTIES FIXTURES_SETUP kiosk_bundle)

# gtest_discover_tests registers the cases at build time; the fixture is attached to all
# of them through the test name prefix below.
add_executable(kiosk_sessions_test sessions_test.cc)
target_link_libraries(kiosk_sessions_test PRIVATE sketchmo_kiosk_sdl GTest::gtest_main
                      sketchmo_warnings)
target_include_directories(kiosk_sessions_test PRIVATE ${SKETCHMO_SOURCE_DIR})
target_compile_definitions(kiosk_sessions_test PRIVATE SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}"
                           KIOSK_TEST_BUNDLE="${_kiosk_bundle}")
gtest_discover_tests(kiosk_sessions_test WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED kiosk_bundle)

# The command line: exit codes and messages.
set(_s ${SKETCHMO_SOURCE_DIR}/tests/data/sessions)
add_test(NAME kiosk_cli_replay_prints_results
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_replay_prints_results PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "sketch 1 \\(5 strokes\\): candidates 49_18.*final screen: playback")
add_test(NAME kiosk_cli_missing_session_fails
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --replay ${_s}/missing.evemu)
set_tests_properties(kiosk_cli_missing_session_fails PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  WILL_FAIL TRUE)
add_test(NAME kiosk_cli_missing_session_says_why
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --replay ${_s}/missing.evemu)
set_tests_properties(kiosk_cli_missing_session_says_why PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "sketchmo-kiosk: .*missing.evemu")
add_test(NAME kiosk_cli_headless_needs_replay
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless)
set_tests_properties(kiosk_cli_headless_needs_replay PROPERTIES
  PASS_REGULAR_EXPRESSION "--headless needs --replay")
add_test(NAME kiosk_cli_rejects_bad_rotation
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --rotate 45
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_rejects_bad_rotation PROPERTIES WILL_FAIL TRUE)

# Flags from a config file (CLI11 INI): the same run as kiosk_cli_replay_prints_results.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kiosk_test.conf
     "bundle = ${_kiosk_bundle}\nheadless = true\nreplay = ${_s}/clean_to_playback.evemu\n")
add_test(NAME kiosk_cli_config_file
         COMMAND sketchmo-kiosk --config ${CMAKE_CURRENT_BINARY_DIR}/kiosk_test.conf)
set_tests_properties(kiosk_cli_config_file PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "final screen: playback")

# The live loop on SDL's dummy video driver, with no tablet: starts, draws, stops on time.
add_test(NAME kiosk_live_dummy_driver_smoke
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --windowed --width 640 --height 360
                 --device /nonexistent/event99 --run-for 1)
set_tests_properties(kiosk_live_dummy_driver_smoke PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  ENVIRONMENT "SDL_VIDEODRIVER=dummy" PASS_REGULAR_EXPRESSION "first frame after.*stopped"
  TIMEOUT 30)

# The committed sessions are what tools/session_gen writes today.
set(_regen ${CMAKE_CURRENT_BINARY_DIR}/regenerated_sessions)
file(MAKE_DIRECTORY ${_regen})
add_test(NAME kiosk_sessions_regenerate_identically
         COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:sketchmo-session-gen> -DBUNDLE=${_kiosk_bundle}
                 -DSRC=${SKETCHMO_SOURCE_DIR} -DOUT=${_regen}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_sessions.cmake)
set_tests_properties(kiosk_sessions_regenerate_identically PROPERTIES
  FIXTURES_REQUIRED kiosk_bundle PASS_REGULAR_EXPRESSION "sessions regenerate identically")

# The live loop writes the session report when SIGTERM stops it (and --run-for, below).
add_test(NAME kiosk_live_report_on_sigterm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_report.sh $<TARGET_FILE:sketchmo-kiosk>
                 ${_kiosk_bundle} ${CMAKE_CURRENT_BINARY_DIR}/live_report)
set_tests_properties(kiosk_live_report_on_sigterm PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "live report on SIGTERM: as expected" TIMEOUT 60)
add_test(NAME kiosk_live_report_on_run_for
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --windowed --width 640 --height 360
                 --device /nonexistent/event99 --run-for 0.5
                 --report ${CMAKE_CURRENT_BINARY_DIR}/live_run_for.json)
set_tests_properties(kiosk_live_report_on_run_for PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  ENVIRONMENT "SDL_VIDEODRIVER=dummy" PASS_REGULAR_EXPRESSION "report .*live_run_for.json.*stopped"
  TIMEOUT 30)
add_test(NAME kiosk_live_report_unwritable_fails
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --windowed --width 640 --height 360
                 --device /nonexistent/event99 --run-for 0.2 --report /nonexistent/dir/r.json)
set_tests_properties(kiosk_live_report_unwritable_fails PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  ENVIRONMENT "SDL_VIDEODRIVER=dummy" WILL_FAIL TRUE TIMEOUT 30)
