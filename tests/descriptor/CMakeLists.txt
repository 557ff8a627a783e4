# SPDX-License-Identifier: MIT
sketchmo_add_test(descriptor_test SOURCES descriptor_test.cc
                  LIBS sketchmo_descriptor sketchmo_alloc_counter)

# ComputeSelected against ComputeDescriptor, on its own and as the engine uses it; with the
# default bundle the build makes (cmake/SketchmoPackage.cmake) when it makes one.
sketchmo_add_test(selected_descriptor_test SOURCES selected_test.cc
                  LIBS sketchmo_descriptor sketchmo_bundle sketchmo_retrieval sketchmo_sketch
                       sketchmo_synthetic_bundle sketchmo_alloc_counter)
if(SKETCHMO_DEFAULT_BUNDLE)
  target_compile_definitions(selected_descriptor_test PRIVATE
                             SKETCHMO_DEFAULT_BUNDLE_PATH="${CMAKE_BINARY_DIR}/default.sketchmo")
  add_dependencies(selected_descriptor_test sketchmo_default_bundle)
endif()
