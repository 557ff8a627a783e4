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
