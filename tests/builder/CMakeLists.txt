# SPDX-License-Identifier: MIT
set(_data ${SKETCHMO_SOURCE_DIR}/tests/data/builder)
set(_assets ${SKETCHMO_SOURCE_DIR}/assets/cmu)

sketchmo_add_test(builder_unit_test SOURCES keyposes_test.cc LIBS sketchmo_builder)
sketchmo_add_test(builder_titles_test SOURCES titles_test.cc LIBS sketchmo_builder sketchmo_bundle)

# A bundle built once from part of the shipped corpus, shared by the tests below: one file of
# each format and naming convention.
set(SKETCHMO_TEST_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/test.sketchmo)
add_test(NAME builder_make_test_bundle
         COMMAND sketchmo-build ${_assets}/amc/02_01.amc.gz ${_assets}/amc/05_13.amc.gz
                 ${_assets}/amc/11_01.amc.gz ${_assets}/bvh/02_0*.bvh.gz
                 ${_assets}/bvh/49_02.bvh.gz ${_assets}/bvh/131_01.bvh.gz
                 ${_assets}/bvh/10_01.bvh.gz ${_assets}/bvh/16_01.bvh.gz
                 --index ${_assets}/index.csv --out ${SKETCHMO_TEST_BUNDLE} -q)
set_tests_properties(builder_make_test_bundle PROPERTIES FIXTURES_SETUP test_bundle)

# The paper's bundle (2GPD dims only, as every bundle before format 4), for the tests that turn
# a bundle into an older format.
set(SKETCHMO_PAPER_TEST_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/paper.sketchmo)
add_test(NAME builder_make_paper_test_bundle
         COMMAND sketchmo-build ${_assets}/amc/02_01.amc.gz ${_assets}/bvh/49_02.bvh.gz
                 --dims 81 --no-joint-coordinates --index ${_assets}/index.csv
                 --out ${SKETCHMO_PAPER_TEST_BUNDLE} -q)
set_tests_properties(builder_make_paper_test_bundle PROPERTIES FIXTURES_SETUP test_bundle)

# CMU's own download layouts as they unpack (tests/data/cmu_layout/README.md): the folders given
# as they stand, the index found beside them.
set(SKETCHMO_CMU_LAYOUT_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/cmu_layout.sketchmo)
add_test(NAME builder_make_cmu_layout_bundle
         COMMAND sketchmo-build ${SKETCHMO_SOURCE_DIR}/tests/data/cmu_layout/allasfamc
                 ${SKETCHMO_SOURCE_DIR}/tests/data/cmu_layout/bvh
                 --out ${SKETCHMO_CMU_LAYOUT_BUNDLE} -q)
# A second setup of the test_bundle fixture: a list value ("a;b") does not survive
# gtest_discover_tests' PROPERTIES, so the tests below require the one fixture name.
set_tests_properties(builder_make_cmu_layout_bundle PROPERTIES FIXTURES_SETUP test_bundle)

sketchmo_add_test(builder_bundle_test SOURCES bundle_test.cc
                  LIBS sketchmo_builder sketchmo_bundle sketchmo_mocap sketchmo_projection
                       sketchmo_retrieval sketchmo_query_json SQLite::SQLite3
                  PROPERTIES FIXTURES_REQUIRED test_bundle)
target_compile_definitions(builder_bundle_test PRIVATE
                           SKETCHMO_CMU_LAYOUT_BUNDLE="${SKETCHMO_CMU_LAYOUT_BUNDLE}"
                           SKETCHMO_TEST_BUNDLE="${SKETCHMO_TEST_BUNDLE}"
                           SKETCHMO_BUILD_TOOL="$<TARGET_FILE:sketchmo-build>")

sketchmo_add_test(builder_search_index_test SOURCES search_index_test.cc
                  LIBS sketchmo_bundle sketchmo_retrieval sketchmo_projection SQLite::SQLite3
                  PROPERTIES FIXTURES_REQUIRED test_bundle)
target_compile_definitions(builder_search_index_test PRIVATE
                           SKETCHMO_CMU_LAYOUT_BUNDLE="${SKETCHMO_CMU_LAYOUT_BUNDLE}"
                           SKETCHMO_PAPER_TEST_BUNDLE="${SKETCHMO_PAPER_TEST_BUNDLE}"
                           SKETCHMO_TEST_BUNDLE="${SKETCHMO_TEST_BUNDLE}")

sketchmo_add_test(builder_bundle_validation_test SOURCES bundle_validation_test.cc
                  LIBS sketchmo_bundle SQLite::SQLite3
                  PROPERTIES FIXTURES_REQUIRED test_bundle TIMEOUT 120)
target_compile_definitions(builder_bundle_validation_test PRIVATE
                           SKETCHMO_TEST_BUNDLE="${SKETCHMO_TEST_BUNDLE}")

# Error messages of the command line tools.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_titles.tsv "# sketchmo-titles 9\n")
add_test(NAME builder_refuses_a_bad_titles_table
         COMMAND sketchmo-build ${_assets}/bvh/49_07.bvh.gz --index ${_assets}/index.csv
                 --titles ${CMAKE_CURRENT_BINARY_DIR}/bad_titles.tsv
                 --out ${CMAKE_CURRENT_BINARY_DIR}/bad_titles.sketchmo -q)
set_tests_properties(builder_refuses_a_bad_titles_table PROPERTIES PASS_REGULAR_EXPRESSION
  "sketchmo-build: [^\n]*bad_titles.tsv:1: first line must be '# sketchmo-titles 1'")
add_test(NAME builder_reports_bad_files_and_goes_on
         COMMAND sketchmo-build ${_data} --out ${CMAKE_CURRENT_BINARY_DIR}/bad.sketchmo -q)
set_tests_properties(builder_reports_bad_files_and_goes_on PROPERTIES PASS_REGULAR_EXPRESSION
  "bad/90_02.bvh:193: frame 5 has 13 values, the hierarchy has 96 channels.*bad/90_03.bvh:190: bad number '1.2.3x'.*bad/90_04.bvh:2: joint names match no known BVH convention.*hostile/91_01.bvh:186: .*motions 1 \\(files skipped 6\\)")
add_test(NAME builder_strict_stops_at_first_bad_file
         COMMAND sketchmo-build ${_data} --strict --out ${CMAKE_CURRENT_BINARY_DIR}/strict.sketchmo)
set_tests_properties(builder_strict_stops_at_first_bad_file PROPERTIES WILL_FAIL TRUE)
add_test(NAME builder_strict_names_the_file
         COMMAND sketchmo-build ${_data} --strict --out ${CMAKE_CURRENT_BINARY_DIR}/strict.sketchmo)
set_tests_properties(builder_strict_names_the_file PROPERTIES PASS_REGULAR_EXPRESSION
  "sketchmo-build: .*bad/90_02.bvh:193: frame 5 has 13 values.*\\(--strict\\)")
add_test(NAME builder_refuses_missing_input
         COMMAND sketchmo-build ${_data}/no_such_folder --out ${CMAKE_CURRENT_BINARY_DIR}/x.sketchmo)
set_tests_properties(builder_refuses_missing_input PROPERTIES PASS_REGULAR_EXPRESSION
  "no_such_folder: no such file or folder")
add_test(NAME inspect_checks_the_test_bundle COMMAND sketchmo-inspect ${SKETCHMO_TEST_BUNDLE})
set_tests_properties(inspect_checks_the_test_bundle PROPERTIES FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "integrity_check: ok.*content_hash: [0-9a-f]+ \\(matches\\)")
add_test(NAME inspect_refuses_a_non_bundle COMMAND sketchmo-inspect ${_data}/90_01.bvh)
set_tests_properties(inspect_refuses_a_non_bundle PROPERTIES PASS_REGULAR_EXPRESSION
  "90_01.bvh: not a bundle")
add_test(NAME inspect_lists_the_curated_titles COMMAND sketchmo-inspect ${SKETCHMO_TEST_BUNDLE})
set_tests_properties(inspect_lists_the_curated_titles PROPERTIES FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "format version 4\\).*\n  05_13    \\* Little leaps / dance: small jetes and a pirouette\n")

# Hostile files (issue 16): each is skipped with PATH:LINE: why and the build goes on; before
# the limits, 91_01 aborted the whole build with std::bad_alloc and 91_02 failed it.
add_test(NAME builder_skips_hostile_files_and_goes_on
         COMMAND sketchmo-build ${_data}/90_01.bvh ${_data}/hostile
                 --out ${CMAKE_CURRENT_BINARY_DIR}/hostile.sketchmo -q)
set_tests_properties(builder_skips_hostile_files_and_goes_on PROPERTIES PASS_REGULAR_EXPRESSION
  "skipped: [^\n]*hostile/91_01.bvh:186: the header claims 2147483647 frames of 96 values, which need at least 412316860223 bytes; the file has 1306 after the header\nskipped: [^\n]*hostile/91_02.bvh:187: frame time 1e300 s is outside the accepted 0.0001 to 1 s\nskipped: [^\n]*hostile/91_03.bvh:12: offset 1e308 is out of range \\(\\|v\\| <= 1e6\\).*motions 1 \\(files skipped 3\\)")
add_test(NAME builder_strict_fails_on_hostile_file
         COMMAND sketchmo-build ${_data}/90_01.bvh ${_data}/hostile --strict
                 --out ${CMAKE_CURRENT_BINARY_DIR}/hostile_strict.sketchmo -q)
set_tests_properties(builder_strict_fails_on_hostile_file PROPERTIES WILL_FAIL TRUE)
add_test(NAME builder_strict_names_the_hostile_file
         COMMAND sketchmo-build ${_data}/90_01.bvh ${_data}/hostile --strict
                 --out ${CMAKE_CURRENT_BINARY_DIR}/hostile_strict.sketchmo -q)
set_tests_properties(builder_strict_names_the_hostile_file PROPERTIES PASS_REGULAR_EXPRESSION
  "sketchmo-build: [^\n]*hostile/91_01.bvh:186: the header claims 2147483647 frames[^\n]*\\(--strict\\)")
# The per-file limits are flags with their defaults in --help, and a lowered one applies.
add_test(NAME builder_help_lists_limits COMMAND sketchmo-build --help)
set_tests_properties(builder_help_lists_limits PROPERTIES PASS_REGULAR_EXPRESSION
  "--max-file-mb[^\n]*=256\n.*--max-inflated-mb[^\n]*=512\n.*--max-line-bytes[^\n]*=1048576\n.*--max-joints[^\n]*=1000\n.*--max-depth[^\n]*=128\n.*--max-channels[^\n]*=6000\n.*--max-frames[^\n]*=1000000\n")
add_test(NAME builder_limit_flag_applies
         COMMAND sketchmo-build ${_data}/90_01.bvh --max-joints 20
                 --out ${CMAKE_CURRENT_BINARY_DIR}/limited.sketchmo -q)
set_tests_properties(builder_limit_flag_applies PROPERTIES PASS_REGULAR_EXPRESSION
  "90_01.bvh:107: more joints than the limit of 20 \\(--max-joints\\)\nsketchmo-build: no motion could be imported \\(1 files skipped\\)")
# A device or FIFO where the builder expects a file is refused at once: before, --index and
# --labels /dev/zero read without end (memory grew until killed) and a FIFO blocked.
add_test(NAME builder_refuses_device_as_index
         COMMAND sketchmo-build ${_data}/90_01.bvh --index /dev/zero
                 --out ${CMAKE_CURRENT_BINARY_DIR}/dev.sketchmo -q)
set_tests_properties(builder_refuses_device_as_index PROPERTIES TIMEOUT 20 PASS_REGULAR_EXPRESSION
  "sketchmo-build: /dev/zero:0: is a character device, not a regular file\n")
add_test(NAME builder_refuses_device_as_labels
         COMMAND sketchmo-build ${_data}/90_01.bvh --labels /dev/zero
                 --out ${CMAKE_CURRENT_BINARY_DIR}/dev.sketchmo -q)
set_tests_properties(builder_refuses_device_as_labels PROPERTIES TIMEOUT 20 PASS_REGULAR_EXPRESSION
  "sketchmo-build: /dev/zero:0: cannot read labels file: /dev/zero: is a character device, not a regular file\n")
add_test(NAME builder_refuses_fifo_as_input
         COMMAND sh -c "rm -f 94_01.bvh && mkfifo 94_01.bvh && exec \"$0\" 94_01.bvh --out fifo.sketchmo -q"
                 $<TARGET_FILE:sketchmo-build>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(builder_refuses_fifo_as_input PROPERTIES TIMEOUT 20 PASS_REGULAR_EXPRESSION
  "sketchmo-build: 94_01.bvh: is a FIFO, not a regular file\n")
# A FIFO as the bundle is refused at once instead of hanging (TIMEOUT).
set(_fifo ${CMAKE_CURRENT_BINARY_DIR}/inspect_bundle.fifo)
add_test(NAME inspect_refuses_a_fifo_without_blocking
         COMMAND sh -c "rm -f \"$1\" && mkfifo \"$1\" && shift && exec \"$@\"" sh ${_fifo}
                 $<TARGET_FILE:sketchmo-inspect> ${_fifo})
set_tests_properties(inspect_refuses_a_fifo_without_blocking PROPERTIES TIMEOUT 20
  PASS_REGULAR_EXPRESSION "sketchmo-inspect: [^\n]*inspect_bundle.fifo: is a FIFO, not a regular file")
# A bundle changed after it was built: inspect still summarises it and reports the mismatch.
set(_changed ${CMAKE_CURRENT_BINARY_DIR}/changed.sketchmo)
add_test(NAME inspect_reports_a_changed_bundle
         COMMAND sh -c "cp \"$1\" \"$2\" && sqlite3 \"$2\" \"UPDATE motions SET description='x' WHERE id=0\" && exec \"$3\" \"$2\""
                 sh ${SKETCHMO_TEST_BUNDLE} ${_changed} $<TARGET_FILE:sketchmo-inspect>)
set_tests_properties(inspect_reports_a_changed_bundle PROPERTIES FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "motions [0-9]+, key postures.*integrity_check: ok\ncontent_hash: [0-9a-f]+ \\(MISMATCH\\)")
# The motion list, checked against the bundle's tables read independently with SQLite.
add_test(NAME inspect_lists_the_motions
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/inspect_motions.py
                 $<TARGET_FILE:sketchmo-inspect> ${SKETCHMO_TEST_BUNDLE})
set_tests_properties(inspect_lists_the_motions PROPERTIES FIXTURES_REQUIRED test_bundle
  PASS_REGULAR_EXPRESSION "inspect --motions: [0-9]+ motions as in the bundle")

# Own libraries (issue 15): any file name, an own index, exit statuses, --strict, --help, and
# the ids through sketchmo-export and sketchmo-query (fixtures: tests/data/own_library).
sketchmo_add_test(builder_own_library_test SOURCES own_library_test.cc
                  LIBS sketchmo_bundle sketchmo_mocap SQLite::SQLite3 ZLIB::ZLIB)
target_compile_definitions(builder_own_library_test PRIVATE
                           SKETCHMO_BUILD_TOOL="$<TARGET_FILE:sketchmo-build>"
                           SKETCHMO_EXPORT_TOOL="$<TARGET_FILE:sketchmo-export>"
                           SKETCHMO_QUERY_TOOL="$<TARGET_FILE:sketchmo-query>")
