# SPDX-License-Identifier: MIT
# ctest -P script: regenerates the kiosk sessions into OUT and checks each .evemu is byte for
# byte the committed one (the generator is deterministic; a change must be committed with it).
execute_process(COMMAND ${GEN} --bundle ${BUNDLE} --device ${SRC}/tests/data/pen/descriptions/Wacom_Intuos5_M_Pen.desc
                        --out-dir ${OUT} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sketchmo-session-gen failed: ${rc}")
endif()
file(GLOB committed RELATIVE ${SRC}/tests/data/sessions ${SRC}/tests/data/sessions/*.evemu)
list(LENGTH committed n)
if(n LESS 10)
  message(FATAL_ERROR "only ${n} sessions committed")
endif()
foreach(f IN LISTS committed)
  # Sessions made by hand (README.md) are not the generator's.
  file(STRINGS ${SRC}/tests/data/sessions/${f} head LIMIT_COUNT 2)
  if(head MATCHES "Hand-made session")
    math(EXPR n "${n} - 1")
    continue()
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/${f} ${SRC}/tests/data/sessions/${f}
                  RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${f}: regenerated file differs from the committed one")
  endif()
endforeach()
message(STATUS "${n} sessions regenerate identically")
