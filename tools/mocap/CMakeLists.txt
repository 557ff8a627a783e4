# SPDX-License-Identifier: MIT
# Motion-capture importers (offline): CMU ASF/AMC and BVH, plain or gzip. Spec: FORMATS.md.
sketchmo_add_library(sketchmo_mocap SOURCES motion.cc text.cc asf_amc.cc bvh.cc
                     PUBLIC sketchmo_skeleton sketchmo_result
                     PRIVATE sketchmo_bundle sketchmo_file_io Eigen3::Eigen ZLIB::ZLIB)
sketchmo_add_program(sketchmo-mocap-dump SOURCES dump_main.cc LIBS sketchmo_mocap CLI11::CLI11)
