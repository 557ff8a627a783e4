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

# Issue 16, hostile input. Limits and refusals line by line, on a synthetic bundle.
sketchmo_add_test(query_limits_test SOURCES query_limits_test.cc
                  LIBS sketchmo_query_json sketchmo_projection sketchmo_synthetic_bundle)

# The stream survives: a number beyond double, a non-UTF-8 byte, an id nested 70,000 deep and
# invalid JSON each get one refusal, and the good query after them is still answered.
add_test(NAME query_command_survives_hostile_lines
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hostile_stream.sh $<TARGET_FILE:sketchmo-query>
                 ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo
                 ${SKETCHMO_SOURCE_DIR}/tests/data/query/queries.jsonl
                 ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set_tests_properties(query_command_survives_hostile_lines PROPERTIES
  FIXTURES_REQUIRED test_bundle TIMEOUT 60
  PASS_REGULAR_EXPRESSION
  "^exit 0\n{\"id\":null,\"ok\":false,\"error\":\"line 1: invalid JSON: \\[json.exception.out_of_range.406\\] number overflow parsing '1e400'\"}\n{\"id\":null,\"ok\":false,\"error\":\"line 2: invalid JSON: [^\n]*caf�[^\n]*\"}\n{\"id\":null,\"ok\":false,\"error\":\"line 3: nesting deeper than 64 levels \\(--max-depth\\)\"}\n{\"id\":null,\"ok\":false,\"error\":\"line 4: invalid JSON: [^\n]*\"}\n{\"id\":1,\"ok\":true,\"candidates\":\\[\\[{\"motion\":[^\n]*\\]\\]}\n$")

# A 1 GB line (and so endless input without a newline) is refused and skipped with bounded
# memory: the address space is capped at 512 MiB, which the old unbounded getline overran.
# ASan reserves far more address space than that, so the sanitizer build runs it uncapped.
if(SKETCHMO_SANITIZE)
  set(_query_memory_cap "")
else()
  set(_query_memory_cap "ulimit -v 524288 && ")
endif()
add_test(NAME query_command_skips_a_1gb_line_in_bounded_memory
         COMMAND sh -c "${_query_memory_cap}(head -c 1000000000 /dev/zero; echo; head -n 1 \"$1\") | \"$0\" --bundle \"$2\""
                 $<TARGET_FILE:sketchmo-query> ${SKETCHMO_SOURCE_DIR}/tests/data/query/queries.jsonl
                 ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo)
set_tests_properties(query_command_skips_a_1gb_line_in_bounded_memory PROPERTIES
  FIXTURES_REQUIRED test_bundle TIMEOUT 120
  PASS_REGULAR_EXPRESSION
  "^{\"id\":null,\"ok\":false,\"error\":\"line 1: longer than 4194304 bytes \\(--max-line-bytes\\); skipped\"}\n{\"id\":1,\"ok\":true,\"candidates\":\\[\\[{\"motion\":[^\n]*\\]\\]}\n$")

# --in must be a regular file: a FIFO (which used to hang the open), a device (which used to
# grow without bound) and a directory are refused at once with what they are.
add_test(NAME query_command_refuses_a_fifo_as_input
         COMMAND sh -c "rm -f \"$1\" && mkfifo \"$1\" && \"$0\" --bundle \"$2\" --in \"$1\"; echo \"exit $?\""
                 $<TARGET_FILE:sketchmo-query> ${CMAKE_CURRENT_BINARY_DIR}/queries.fifo
                 ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo)
set_tests_properties(query_command_refuses_a_fifo_as_input PROPERTIES
  FIXTURES_REQUIRED test_bundle TIMEOUT 20
  PASS_REGULAR_EXPRESSION "^sketchmo-query: [^\n]*queries.fifo: is a FIFO, not a regular file\nexit 1\n$")
add_test(NAME query_command_refuses_a_device_as_input
         COMMAND sh -c "\"$0\" --bundle \"$1\" --in /dev/zero; echo \"exit $?\""
                 $<TARGET_FILE:sketchmo-query> ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo)
set_tests_properties(query_command_refuses_a_device_as_input PROPERTIES
  FIXTURES_REQUIRED test_bundle TIMEOUT 20
  PASS_REGULAR_EXPRESSION "^sketchmo-query: /dev/zero: is a character device, not a regular file\nexit 1\n$")
add_test(NAME query_command_refuses_a_directory_as_input
         COMMAND sh -c "\"$0\" --bundle \"$1\" --in \"$2\"; echo \"exit $?\""
                 $<TARGET_FILE:sketchmo-query> ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo
                 ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(query_command_refuses_a_directory_as_input PROPERTIES
  FIXTURES_REQUIRED test_bundle TIMEOUT 20
  PASS_REGULAR_EXPRESSION "^sketchmo-query: [^\n]*: is a directory, not a regular file\nexit 1\n$")
# Standard input stays usable: - names it.
add_test(NAME query_command_reads_stdin_as_dash
         COMMAND sh -c "head -n 1 \"$1\" | \"$0\" --bundle \"$2\" --in -"
                 $<TARGET_FILE:sketchmo-query> ${SKETCHMO_SOURCE_DIR}/tests/data/query/queries.jsonl
                 ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo)
set_tests_properties(query_command_reads_stdin_as_dash PROPERTIES
  FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "^{\"id\":1,\"ok\":true,\"candidates\":\\[\\[{\"motion\":[^\n]*\\]\\]}\n$")

# The limits and their defaults are shown by --help; values out of a flag's range are refused.
add_test(NAME query_command_help_shows_the_limits COMMAND sketchmo-query --help)
set_tests_properties(query_command_help_shows_the_limits PROPERTIES
  PASS_REGULAR_EXPRESSION
  "--max-line-bytes[^\n]*=4194304.*--max-depth[^\n]*=64.*--max-strokes[^\n]*=64.*--max-points[^\n]*=65536")
add_test(NAME query_command_refuses_a_huge_top
         COMMAND sh -c "\"$0\" --bundle none.sketchmo --top 1000000000000 2>&1; echo \"exit $?\""
                 $<TARGET_FILE:sketchmo-query>)
set_tests_properties(query_command_refuses_a_huge_top PROPERTIES
  PASS_REGULAR_EXPRESSION "^--top: Value 1000000000000 not in range 1 to 64\n[^\n]*\nexit 2\n$")
# A FIFO as the bundle is refused at once instead of hanging (TIMEOUT).
set(_fifo ${CMAKE_CURRENT_BINARY_DIR}/query_bundle.fifo)
add_test(NAME query_command_refuses_a_fifo_without_blocking
         COMMAND sh -c "rm -f \"$1\" && mkfifo \"$1\" && shift && exec \"$@\"" sh ${_fifo}
                 $<TARGET_FILE:sketchmo-query> --bundle ${_fifo})
set_tests_properties(query_command_refuses_a_fifo_without_blocking PROPERTIES TIMEOUT 20
  PASS_REGULAR_EXPRESSION "sketchmo-query: [^\n]*query_bundle.fifo: is a FIFO, not a regular file")
# A bundle changed after it was built is refused by its content hash, unless --no-hash-check.
set(_changed ${CMAKE_CURRENT_BINARY_DIR}/changed.sketchmo)
set(_edit "cp \"$1\" \"$2\" && sqlite3 \"$2\" \"UPDATE motions SET description='x' WHERE id=0\"")
add_test(NAME query_command_refuses_a_changed_bundle
         COMMAND sh -c "${_edit} && exec \"$3\" --bundle \"$2\" --in \"$4\""
                 sh ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo ${_changed}
                 $<TARGET_FILE:sketchmo-query> ${SKETCHMO_SOURCE_DIR}/tests/data/query/queries.jsonl)
set_tests_properties(query_command_refuses_a_changed_bundle PROPERTIES FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "sketchmo-query: [^\n]*changed.sketchmo: content hash [0-9a-f]+ differs from meta.content_hash")
add_test(NAME query_command_loads_a_changed_bundle_without_the_hash_check
         COMMAND sh -c "${_edit} && exec \"$3\" --bundle \"$2\" --no-hash-check --in \"$4\""
                 sh ${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo ${_changed}.nohash
                 $<TARGET_FILE:sketchmo-query> ${SKETCHMO_SOURCE_DIR}/tests/data/query/queries.jsonl)
set_tests_properties(query_command_loads_a_changed_bundle_without_the_hash_check PROPERTIES
  FIXTURES_REQUIRED test_bundle PASS_REGULAR_EXPRESSION "^{\"id\":1,\"ok\":true,\"candidates\"")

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
