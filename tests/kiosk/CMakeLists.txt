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

# Hostile sessions and outputs (issue 16): each case replays on the test bundle.
add_executable(kiosk_hostile_test hostile_test.cc)
target_link_libraries(kiosk_hostile_test PRIVATE sketchmo_kiosk_app GTest::gtest_main
                      sketchmo_warnings)
target_include_directories(kiosk_hostile_test PRIVATE ${SKETCHMO_SOURCE_DIR})
target_compile_definitions(kiosk_hostile_test PRIVATE SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}"
                           KIOSK_TEST_BUNDLE="${_kiosk_bundle}")
gtest_discover_tests(kiosk_hostile_test WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60 TEST_PREFIX "kiosk_hostile."
                     PROPERTIES FIXTURES_REQUIRED kiosk_bundle TIMEOUT 120)

# The flags that raise the session limits, and a device that is not a session.
add_test(NAME kiosk_cli_session_event_limit
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --max-session-events 10
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_session_event_limit PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "clean_to_playback.evemu:[0-9]+: more than 10 events, over the limit")
add_test(NAME kiosk_cli_session_byte_limit
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --max-session-bytes 100
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_session_byte_limit PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "bytes, over the limit of 100")
add_test(NAME kiosk_cli_session_limits_raised
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --max-session-line 1000000
                 --max-session-bytes 1000000000 --max-session-events 100000000
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_session_limits_raised PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  PASS_REGULAR_EXPRESSION "final screen: playback")
add_test(NAME kiosk_cli_replay_dev_zero_is_refused
         COMMAND sketchmo-kiosk --bundle ${_kiosk_bundle} --headless --replay /dev/zero)
set_tests_properties(kiosk_cli_replay_dev_zero_is_refused PROPERTIES FIXTURES_REQUIRED kiosk_bundle
  TIMEOUT 30
  PASS_REGULAR_EXPRESSION "sketchmo-kiosk: /dev/zero: is a character device, not a regular file")
