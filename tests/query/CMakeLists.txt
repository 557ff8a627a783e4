# SPDX-License-Identifier: MIT
# sketchmo-query end to end: one answer line per query, in order, on the builder's test bundle
# (the last is a natural 4-stroke figure: head loop, body, arms as one stroke, legs as one V).
add_test(NAME query_command_answers_each_line_in_order
         COMMAND sketchmo-query --bundle ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo --json
                 --in ${SKETCHMO_SOURCE_DIR}/tests/data/query/queries.jsonl)
set_tests_properties(query_command_answers_each_line_in_order PROPERTIES
  FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION
  "^{\"id\":1,\"ok\":true,\"candidates\":\\[\\[{\"motion\":\"[0-9]+_[0-9]+\",\"time_s\":[0-9.]+,\"frame\":[0-9]+,\"view\":[1-8],\"distance\":[0-9.]+},{[^]]*},{[^]]*},{[^]]*}\\]\\]}\n{\"id\":\"two\",\"ok\":false,\"error\":\"sketch 1: Please draw the figure in 3 to 7 lines[^\n]*\"}\n{\"id\":null,\"ok\":false,\"error\":\"line 4: invalid JSON[^\n]*\n{\"id\":\\[3\\],\"ok\":true,\"candidates\":\\[\\[[^\n]*\\]\\],\"motions\":\\[{\"motion\":\"[0-9]+_[0-9]+\",\"cost\":[0-9.]+,\"times_s\":\\[[^\n]*\"complete\":(true|false)}[^\n]*\\]}\n{\"id\":\"natural\",\"ok\":true,\"candidates\":\\[\\[{\"motion\"[^\n]*\\]\\]}\n$")
add_test(NAME query_command_refuses_a_missing_bundle
         COMMAND sketchmo-query --bundle ${CMAKE_CURRENT_BINARY_DIR}/none.sketchmo)
set_tests_properties(query_command_refuses_a_missing_bundle PROPERTIES
  PASS_REGULAR_EXPRESSION "sketchmo-query: .*none.sketchmo: cannot open")

# Query by example: a frame of a motion file as the posture (QUERY.md).
sketchmo_add_test(query_pose_test SOURCES pose_query_test.cc
                  LIBS sketchmo_pose_query sketchmo_query_json sketchmo_bundle sketchmo_retrieval
                       sketchmo_mocap
                  PROPERTIES FIXTURES_REQUIRED test_bundle)
target_compile_definitions(query_pose_test PRIVATE
                           SKETCHMO_TEST_BUNDLE="${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo"
                           SKETCHMO_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_test(NAME query_command_example_file_as_a_sequence
         COMMAND sketchmo-query --bundle ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo
                 --root ${SKETCHMO_SOURCE_DIR}/assets/cmu --example bvh/49_02.bvh.gz
                 --example-frames 200,400)
set_tests_properties(query_command_example_file_as_a_sequence PROPERTIES
  FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "^{\"id\":\"example\",\"ok\":true,\"candidates\":\\[\\[{\"motion\":\"49_02\",[^\n]*\\]\\],\"motions\":\\[{\"motion\":\"49_02\",\"cost\":[0-9.]+,\"times_s\":\\[")
add_test(NAME query_command_example_refuses_an_escape
         COMMAND sketchmo-query --bundle ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo
                 --root ${SKETCHMO_SOURCE_DIR}/assets/cmu/bvh --example ../amc/02_01.amc.gz
                 --example-frames 10)
set_tests_properties(query_command_example_refuses_an_escape PROPERTIES
  FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "\"ok\":false,\"error\":\"sketch 1: pose: \\.\\./amc/02_01\\.amc\\.gz: resolves outside --root")
add_test(NAME query_command_example_needs_frames
         COMMAND sketchmo-query --bundle ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo
                 --example bvh/49_02.bvh.gz)
set_tests_properties(query_command_example_needs_frames PROPERTIES
  PASS_REGULAR_EXPRESSION "--example needs --example-frames with 1 to 8 frames")
