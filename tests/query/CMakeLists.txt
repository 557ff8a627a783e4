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
