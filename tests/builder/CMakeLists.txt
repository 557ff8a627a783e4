# SPDX-License-Identifier: MIT
set(_data ${SKETCHMO_SOURCE_DIR}/tests/data/builder)
set(_assets ${SKETCHMO_SOURCE_DIR}/assets/cmu)

sketchmo_add_test(builder_unit_test SOURCES keyposes_test.cc LIBS sketchmo_builder)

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

# CMU's own download layouts as they unpack (tests/data/cmu_layout/README.md): the folders given
# as they stand, the index found beside them.
set(SKETCHMO_CMU_LAYOUT_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/cmu_layout.sketchmo)
add_test(NAME builder_make_cmu_layout_bundle
         COMMAND sketchmo-build ${SKETCHMO_SOURCE_DIR}/tests/data/cmu_layout/allasfamc
                 ${SKETCHMO_SOURCE_DIR}/tests/data/cmu_layout/bvh
                 --out ${SKETCHMO_CMU_LAYOUT_BUNDLE} -q)
set_tests_properties(builder_make_cmu_layout_bundle PROPERTIES FIXTURES_SETUP cmu_layout)

sketchmo_add_test(builder_bundle_test SOURCES bundle_test.cc
                  LIBS sketchmo_builder sketchmo_bundle sketchmo_mocap sketchmo_projection
                       sketchmo_retrieval sketchmo_query_json SQLite::SQLite3
                  PROPERTIES FIXTURES_REQUIRED "test_bundle;cmu_layout")
target_compile_definitions(builder_bundle_test PRIVATE
                           SKETCHMO_CMU_LAYOUT_BUNDLE="${SKETCHMO_CMU_LAYOUT_BUNDLE}"
                           SKETCHMO_TEST_BUNDLE="${SKETCHMO_TEST_BUNDLE}"
                           SKETCHMO_BUILD_TOOL="$<TARGET_FILE:sketchmo-build>")

# Error messages of the command line tools.
add_test(NAME builder_reports_bad_files_and_goes_on
         COMMAND sketchmo-build ${_data} --out ${CMAKE_CURRENT_BINARY_DIR}/bad.sketchmo -q)
set_tests_properties(builder_reports_bad_files_and_goes_on PROPERTIES PASS_REGULAR_EXPRESSION
  "bad/90_02.bvh:193: frame 5 has 13 values, the hierarchy has 96 channels.*bad/90_03.bvh:190: bad number '1.2.3x'.*bad/90_04.bvh:2: joint names match no known BVH convention.*motions 1 \\(files skipped 3\\)")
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
