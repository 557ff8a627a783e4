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

# Text into boxes, with a known measure; then every screen's text against its panels with the
# real font and the shipped bundle's titles.
# The message catalogues: the shipped ones complete, the reader's errors.
sketchmo_add_test(kiosk_messages_test SOURCES messages_test.cc LIBS sketchmo_kiosk_messages)
sketchmo_add_test(kiosk_text_fit_test SOURCES text_fit_test.cc LIBS sketchmo_kiosk_render)
sketchmo_add_test(kiosk_layout_test SOURCES layout_test.cc LIBS sketchmo_kiosk_sdl
                  PROPERTIES FIXTURES_REQUIRED kiosk_bundle TIMEOUT 300)
target_compile_definitions(kiosk_layout_test PRIVATE KIOSK_TEST_BUNDLE="${_kiosk_bundle}")

# Playback's floor, ghosts and trails, and the screens' fade-in, on the shipped corpus.
sketchmo_add_test(kiosk_playback_look_test SOURCES playback_look_test.cc LIBS sketchmo_kiosk_app
                  PROPERTIES FIXTURES_REQUIRED kiosk_bundle TIMEOUT 120)
target_compile_definitions(kiosk_playback_look_test PRIVATE KIOSK_TEST_BUNDLE="${_kiosk_bundle}")

# The attract loop's lessons: accepted by the sketch reader, timed, drawn under a hand.
sketchmo_add_test(kiosk_lessons_test SOURCES lessons_test.cc LIBS sketchmo_kiosk_sdl
                  PROPERTIES FIXTURES_REQUIRED kiosk_bundle TIMEOUT 120)
target_compile_definitions(kiosk_lessons_test PRIVATE KIOSK_TEST_BUNDLE="${_kiosk_bundle}")

# The out-of-order state: flow, screen, and headless replays on bundles that cannot be used.
add_executable(kiosk_out_of_order_test out_of_order_test.cc)
target_link_libraries(kiosk_out_of_order_test PRIVATE sketchmo_kiosk_sdl SQLite::SQLite3
                      GTest::gtest_main sketchmo_warnings)
target_include_directories(kiosk_out_of_order_test PRIVATE ${SKETCHMO_SOURCE_DIR})
target_compile_definitions(kiosk_out_of_order_test PRIVATE
                           SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}"
                           KIOSK_TEST_BUNDLE="${_kiosk_bundle}")
gtest_discover_tests(kiosk_out_of_order_test WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED kiosk_bundle TIMEOUT 120)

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

# A bundle that cannot be used: the headless run shows, shoots and reports the out-of-order
# screen and exits 1; a FIFO is refused at once instead of hanging (TIMEOUT).
add_test(NAME kiosk_cli_missing_bundle_is_out_of_order
         COMMAND sketchmo-kiosk --bundle ${CMAKE_CURRENT_BINARY_DIR}/none.sketchmo --headless
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_missing_bundle_is_out_of_order PROPERTIES PASS_REGULAR_EXPRESSION
  "(final screen: out_of_order\n.*out of order: [^\n]*none.sketchmo: cannot open|out of order: [^\n]*none.sketchmo: cannot open.*final screen: out_of_order\n)")
add_test(NAME kiosk_cli_missing_bundle_exits_1
         COMMAND sketchmo-kiosk --bundle ${CMAKE_CURRENT_BINARY_DIR}/none.sketchmo --headless
                 --replay ${_s}/clean_to_playback.evemu -q)
set_tests_properties(kiosk_cli_missing_bundle_exits_1 PROPERTIES WILL_FAIL TRUE)
set(_fifo ${CMAKE_CURRENT_BINARY_DIR}/kiosk_bundle.fifo)
add_test(NAME kiosk_cli_fifo_bundle_does_not_block
         COMMAND sh -c "rm -f \"$1\" && mkfifo \"$1\" && shift && exec \"$@\"" sh ${_fifo}
                 $<TARGET_FILE:sketchmo-kiosk> --bundle ${_fifo} --headless
                 --replay ${_s}/clean_to_playback.evemu)
set_tests_properties(kiosk_cli_fifo_bundle_does_not_block PROPERTIES TIMEOUT 20
  PASS_REGULAR_EXPRESSION "out of order: .*kiosk_bundle.fifo: is a FIFO, not a regular file")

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

# Live with a bundle that cannot be used: it stays up on the out-of-order screen (no exit for
# systemd to restart into the same error), logs why, and stops on time.
add_test(NAME kiosk_live_out_of_order_stays_up
         COMMAND sketchmo-kiosk --bundle ${CMAKE_CURRENT_BINARY_DIR}/none.sketchmo --windowed
                 --width 640 --height 360 --device /nonexistent/event99 --run-for 1
                 --bundle-retry 0.5)
set_tests_properties(kiosk_live_out_of_order_stays_up PROPERTIES
  ENVIRONMENT "SDL_VIDEODRIVER=dummy" TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "out of order: [^\n]*none.sketchmo: cannot open: No such file[^\n]*\n.*first frame after.*stopped")

# ... and goes back into service once a good bundle appears at its path (put in place by rename,
# as sketchmo-build does).
set(_late ${CMAKE_CURRENT_BINARY_DIR}/late.sketchmo)
add_test(NAME kiosk_live_back_in_service_when_the_bundle_appears
         COMMAND sh -c "rm -f \"$2\"; \"$1\" --bundle \"$2\" --windowed --width 640 --height 360 --device /nonexistent/event99 --run-for 8 --bundle-retry 0.5 & sleep 1; cp \"$3\" \"$2.tmp\" && mv \"$2.tmp\" \"$2\"; wait $!"
                 sh $<TARGET_FILE:sketchmo-kiosk> ${_late} ${_kiosk_bundle})
set_tests_properties(kiosk_live_back_in_service_when_the_bundle_appears PROPERTIES
  FIXTURES_REQUIRED kiosk_bundle ENVIRONMENT "SDL_VIDEODRIVER=dummy" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "out of order: [^\n]*late.sketchmo: cannot open.*late.sketchmo loaded: back in service.*stopped")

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

# The systemd heartbeat: the seam on a fake clock, the notifier on a socket of the test's, and
# the live kiosk sending READY, WATCHDOG and STOPPING (firmware_app/service/notify.h).
add_executable(kiosk_heartbeat_test heartbeat_test.cc)
target_link_libraries(kiosk_heartbeat_test PRIVATE sketchmo_kiosk_app sketchmo_kiosk_service
                      GTest::gtest_main sketchmo_warnings)
target_include_directories(kiosk_heartbeat_test PRIVATE ${SKETCHMO_SOURCE_DIR})
target_compile_definitions(kiosk_heartbeat_test PRIVATE KIOSK_TEST_BUNDLE="${_kiosk_bundle}")
# The live runs need a kiosk that speaks sd_notify; without libsystemd they are not built (the
# notifier test then checks that nothing is claimed or sent).
if(LIBSYSTEMD_FOUND)
  target_compile_definitions(kiosk_heartbeat_test PRIVATE
                             KIOSK_BINARY="$<TARGET_FILE:sketchmo-kiosk>")
endif()
add_dependencies(kiosk_heartbeat_test sketchmo-kiosk)
gtest_discover_tests(kiosk_heartbeat_test DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED kiosk_bundle TIMEOUT 90)
