# SPDX-License-Identifier: MIT
sketchmo_add_test(eval_test SOURCES eval_test.cc
                  LIBS sketchmo_eval sketchmo_sketch sketchmo_projection)

sketchmo_add_test(eval_floor_test SOURCES eval_floor_test.cc LIBS sketchmo_eval sketchmo_builder)
if(SKETCHMO_SANITIZE)
  # Sanitizer builds take a smaller sample to stay within the 2-minute budget.
  target_compile_definitions(eval_floor_test PRIVATE SKETCHMO_EVAL_SANITIZED=1)
endif()

# The command line refuses a run without a bundle or corpus, and says why.
add_test(NAME eval_cli_needs_input COMMAND sketchmo-eval --out ${CMAKE_CURRENT_BINARY_DIR}/none)
set_tests_properties(eval_cli_needs_input PROPERTIES
                     PASS_REGULAR_EXPRESSION "give exactly one of --bundle and --corpus")
add_test(NAME eval_cli_bad_bundle
         COMMAND sketchmo-eval --bundle ${CMAKE_CURRENT_BINARY_DIR}/missing.sketchmo
                 --out ${CMAKE_CURRENT_BINARY_DIR}/none)
set_tests_properties(eval_cli_bad_bundle PROPERTIES PASS_REGULAR_EXPRESSION "sketchmo-eval: .*missing.sketchmo")

# The report's bundle is the current builder's (issue 12): docs/eval/report.md must name the
# content hash of the default bundle that sketchmo-build makes from the shipped corpus.
set(_eval_bundle ${CMAKE_CURRENT_BINARY_DIR}/eval_default.sketchmo)
add_test(NAME eval_make_default_bundle
         COMMAND sketchmo-build ${SKETCHMO_SOURCE_DIR}/assets/cmu --out ${_eval_bundle} -q)
set_tests_properties(eval_make_default_bundle PROPERTIES FIXTURES_SETUP eval_default_bundle)
# add_report_hash_test(NAME REPORT): the check of report_hash.cmake on REPORT.
function(add_report_hash_test name report)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DREPORT=${report} -DBUNDLE=${_eval_bundle}
                   -DINSPECT=$<TARGET_FILE:sketchmo-inspect>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/report_hash.cmake)
endfunction()
add_report_hash_test(eval_report_bundle_hash_is_current ${SKETCHMO_SOURCE_DIR}/docs/eval/report.md)
set_tests_properties(eval_report_bundle_hash_is_current PROPERTIES
                     FIXTURES_REQUIRED eval_default_bundle)
# The check itself: it names both hashes on a planted wrong one ...
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/planted_report.md
     "Regenerate:\n\n    sketchmo-eval --planted\n\n- bundle: x (content hash 0123456789abcdef)\n")
add_report_hash_test(eval_report_hash_check_fails_on_planted_hash
                     ${CMAKE_CURRENT_BINARY_DIR}/planted_report.md)
set_tests_properties(eval_report_hash_check_fails_on_planted_hash PROPERTIES
  FIXTURES_REQUIRED eval_default_bundle
  PASS_REGULAR_EXPRESSION "names bundle content hash 0123456789abcdef; the current builder makes [0-9a-f]+.*sketchmo-eval --planted")
# ... and passes on a report that sketchmo-eval writes now, as the regeneration does
# (--corpus: the bundle built in-process; a few queries, no baselines, no sweep).
set(_fresh ${CMAKE_CURRENT_BINARY_DIR}/fresh_report)
add_test(NAME eval_make_fresh_report
         COMMAND sketchmo-eval --corpus ${SKETCHMO_SOURCE_DIR}/assets/cmu --out ${_fresh}
                 --queries 5 --sequences 0 --no-baselines --no-habits --sweep 0
                 --rarity-draws 0 --fisher-samples 0)
set_tests_properties(eval_make_fresh_report PROPERTIES FIXTURES_SETUP eval_fresh_report)
add_report_hash_test(eval_report_hash_check_passes_on_fresh_report ${_fresh}/report.md)
set_tests_properties(eval_report_hash_check_passes_on_fresh_report PROPERTIES
                     FIXTURES_REQUIRED "eval_default_bundle;eval_fresh_report")
add_test(NAME eval_cli_unknown_habit
         COMMAND sketchmo-eval --corpus ${SKETCHMO_SOURCE_DIR}/assets/cmu --habit stickman
                 --out ${CMAKE_CURRENT_BINARY_DIR}/none)
set_tests_properties(eval_cli_unknown_habit PROPERTIES
                     PASS_REGULAR_EXPRESSION "--habit stickman: not a habit")
