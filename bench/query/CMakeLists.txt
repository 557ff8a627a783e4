# SPDX-License-Identifier: MIT
add_executable(bench_query bench_query.cc)
target_link_libraries(bench_query PRIVATE sketchmo_retrieval sketchmo_projection sketchmo_bundle
                      CLI11::CLI11 sketchmo_warnings)
target_include_directories(bench_query PRIVATE ${SKETCHMO_SOURCE_DIR})

# The accuracy measurements of core/retrieval/RETRIEVAL.md (uses the evaluation's simulator).
add_executable(rerank_experiment rerank_experiment.cc)
target_link_libraries(rerank_experiment PRIVATE sketchmo_eval sketchmo_retrieval sketchmo_sketch
                      sketchmo_bundle CLI11::CLI11 sketchmo_warnings)
target_include_directories(rerank_experiment PRIVATE ${SKETCHMO_SOURCE_DIR})

# The pool variants of RETRIEVAL.md's "The pool's second search" (sketchmo-eval's queries).
add_executable(pool_experiment pool_experiment.cc)
target_link_libraries(pool_experiment PRIVATE sketchmo_eval sketchmo_retrieval sketchmo_bundle
                      CLI11::CLI11 sketchmo_warnings)
target_include_directories(pool_experiment PRIVATE ${SKETCHMO_SOURCE_DIR})
