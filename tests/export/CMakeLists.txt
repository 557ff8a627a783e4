# SPDX-License-Identifier: MIT
# sketchmo-export end to end on the builder's test bundle: every exported BVH is re-imported
# through tools/mocap and compared with the source.
sketchmo_add_test(export_test SOURCES export_test.cc
                  LIBS sketchmo_export sketchmo_bundle sketchmo_mocap
                  PROPERTIES FIXTURES_REQUIRED test_bundle)
target_compile_definitions(export_test PRIVATE
                           SKETCHMO_TEST_BUNDLE="${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo"
                           SKETCHMO_EXPORT_TOOL="$<TARGET_FILE:sketchmo-export>"
                           SKETCHMO_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
