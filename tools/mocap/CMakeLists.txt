# SPDX-License-Identifier: MIT
# Motion-capture importers (offline): CMU ASF/AMC and BVH, plain or gzip. Spec: FORMATS.md.
add_library(sketchmo_mocap STATIC motion.cc text.cc asf_amc.cc bvh.cc)
target_include_directories(sketchmo_mocap PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_mocap PUBLIC sketchmo_skeleton PRIVATE Eigen3::Eigen ZLIB::ZLIB
                      sketchmo_warnings)

add_executable(sketchmo-mocap-dump dump_main.cc)
target_link_libraries(sketchmo-mocap-dump PRIVATE sketchmo_mocap CLI11::CLI11 sketchmo_warnings)
