# SPDX-License-Identifier: MIT
# Fuzz harnesses, one per parser (FUZZING.md). Each source defines LLVMFuzzerTestOneInput and
# builds two ways:
#   fuzz_replay_NAME  always: replays tests/data/fuzz/NAME/ (seeds and every saved crash) as
#                     the ctest test fuzz_corpus_NAME, in every tree (so under ASan + UBSan too)
#   fuzz_NAME         with SKETCHMO_FUZZ (clang): the libFuzzer binary, and the ctest test
#                     fuzz_brief_NAME (label fuzz) that fuzzes for SKETCHMO_FUZZ_SECONDS
set(_corpus ${SKETCHMO_SOURCE_DIR}/tests/data/fuzz)
set(SKETCHMO_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz_brief_* test fuzzes")

# name -> libraries
set(_libs_sketch sketchmo_sketch)
set(_libs_evemu sketchmo_pen_session sketchmo_input)
set(_libs_libinput_record sketchmo_pen_session sketchmo_input)
set(_libs_bvh sketchmo_mocap)
set(_libs_bvh_gz sketchmo_mocap)
set(_libs_amc sketchmo_mocap)
set(_libs_asf sketchmo_mocap)
set(_libs_bundle sketchmo_bundle sketchmo_retrieval)
set(_libs_query_line sketchmo_query_json sketchmo_bundle sketchmo_retrieval)
set(_harnesses sketch evemu libinput_record bvh bvh_gz amc asf bundle query_line)

function(_sketchmo_fuzz_target target name)
  target_link_libraries(${target} PRIVATE ${_libs_${name}} sketchmo_warnings)
  target_include_directories(${target} PRIVATE ${SKETCHMO_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    SKETCHMO_SOURCE_DIR="${SKETCHMO_SOURCE_DIR}"
    SKETCHMO_FUZZ_DEFAULT_BUNDLE="${CMAKE_BINARY_DIR}/tests/builder/test.sketchmo")
endfunction()

foreach(name IN LISTS _harnesses)
  add_executable(fuzz_replay_${name} fuzz_${name}.cc replay_main.cc)
  _sketchmo_fuzz_target(fuzz_replay_${name} ${name})
  add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay_${name} ${_corpus}/${name})
  set_tests_properties(fuzz_corpus_${name} PROPERTIES PASS_REGULAR_EXPRESSION "replayed [1-9]")
  if(SKETCHMO_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cc)
    _sketchmo_fuzz_target(fuzz_${name} ${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # New inputs go to the build tree; the saved corpus in the source tree is read only.
    set(_work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${_work})
    add_test(NAME fuzz_brief_${name}
             COMMAND fuzz_${name} -max_total_time=${SKETCHMO_FUZZ_SECONDS} -timeout=10
                     -rss_limit_mb=2048 -print_final_stats=1
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-
                     ${_work} ${_corpus}/${name})
    set_tests_properties(fuzz_brief_${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  endif()
endforeach()
foreach(name query_line)
  set_tests_properties(fuzz_corpus_${name} PROPERTIES FIXTURES_REQUIRED test_bundle)
  if(SKETCHMO_FUZZ)
    set_tests_properties(fuzz_brief_${name} PROPERTIES FIXTURES_REQUIRED test_bundle)
  endif()
endforeach()
