# SPDX-License-Identifier: MIT
add_library(sketchmo_synthetic_bundle STATIC synthetic_bundle.cc)
target_include_directories(sketchmo_synthetic_bundle PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_synthetic_bundle PUBLIC sketchmo_bundle
                      PRIVATE sketchmo_descriptor sketchmo_projection sketchmo_warnings)
sketchmo_add_test(retrieval_test SOURCES retrieval_test.cc
                  LIBS sketchmo_retrieval sketchmo_projection sketchmo_sketch
                       sketchmo_synthetic_bundle sketchmo_alloc_counter)
# The thread-safety test; tools/check --tsan builds and runs only this target.
sketchmo_add_test(retrieval_thread_test SOURCES thread_test.cc
                  LIBS sketchmo_retrieval sketchmo_projection sketchmo_synthetic_bundle
                       Threads::Threads
                  PROPERTIES LABELS tsan)
if(SKETCHMO_DEFAULT_BUNDLE)
  target_compile_definitions(retrieval_thread_test PRIVATE
                             SKETCHMO_DEFAULT_BUNDLE_PATH="${CMAKE_BINARY_DIR}/default.sketchmo")
  add_dependencies(retrieval_thread_test sketchmo_default_bundle)
endif()
sketchmo_add_test(rerank_test SOURCES rerank_test.cc
                  LIBS sketchmo_retrieval sketchmo_projection sketchmo_sketch
                       sketchmo_synthetic_bundle sketchmo_alloc_counter)
sketchmo_add_test(sequence_test SOURCES sequence_test.cc
                  LIBS sketchmo_retrieval sketchmo_projection sketchmo_synthetic_bundle
                       sketchmo_alloc_counter)
sketchmo_add_test(partial_test SOURCES partial_test.cc
                  LIBS sketchmo_retrieval sketchmo_projection sketchmo_sketch
                       sketchmo_synthetic_bundle sketchmo_alloc_counter)
sketchmo_add_test(best_sink_test SOURCES best_sink_test.cc LIBS sketchmo_retrieval)
sketchmo_add_test(consensus_test SOURCES consensus_test.cc
                  LIBS sketchmo_retrieval sketchmo_synthetic_bundle)
