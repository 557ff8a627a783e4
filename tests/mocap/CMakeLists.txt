# SPDX-License-Identifier: MIT
sketchmo_add_test(mocap_test SOURCES mocap_test.cc LIBS sketchmo_mocap)

# The dump command, through ctest: one run that prints a Daz file, one that must refuse an AMC
# whose subject has no skeleton.
add_test(NAME mocap_dump_prints_frame
         COMMAND sketchmo-mocap-dump tests/data/mocap/11_01.bvh.gz --frame 10 --index
                 assets/cmu/index.csv
         WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR})
set_tests_properties(mocap_dump_prints_frame PROPERTIES PASS_REGULAR_EXPRESSION
                     "format bvh-daz\nfps 120 \\(file says 120[^\n]*\nframes 597\n.*frame 10 ")
add_test(NAME mocap_dump_refuses_amc_without_asf
         COMMAND sketchmo-mocap-dump tests/data/mocap/noskel/13_29.amc
         WORKING_DIRECTORY ${SKETCHMO_SOURCE_DIR})
set_tests_properties(mocap_dump_refuses_amc_without_asf PROPERTIES PASS_REGULAR_EXPRESSION
                     "error: tests/data/mocap/noskel/13_29.amc:0: no skeleton for subject 13")

# Hostile and damaged files under the default limits (issue 16); uses only the public import
# call, so it also builds against the importers as they were before the limits.
sketchmo_add_test(mocap_hostile_test SOURCES hostile_test.cc LIBS sketchmo_mocap ZLIB::ZLIB)
# Each per-file limit lowered below a real file's needs.
sketchmo_add_test(mocap_limits_test SOURCES limits_test.cc LIBS sketchmo_mocap ZLIB::ZLIB)
# Own libraries: ids from any file name, own AMC pairing, the sketchmo index (issue 15).
sketchmo_add_test(mocap_own_names_test SOURCES own_names_test.cc LIBS sketchmo_mocap ZLIB::ZLIB)
