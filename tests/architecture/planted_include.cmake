# SPDX-License-Identifier: MIT
# Plants wrong-way includes in a scratch tree and expects check_includes.cmake to fail on each,
# naming the file and line; then expects a clean scratch tree to pass.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(WRITE ${WORK}/firmware_app/app/planted.cc
     "// planted\n#include \"core/bundle/bundle.h\"\n#include \"tools/builder/build_bundle.h\"\n")
file(WRITE ${WORK}/core/sketch/planted.h "#pragma once\n#include <SDL2/SDL.h>\n")
file(WRITE ${WORK}/formats/pen_session/planted.h "#include \"firmware_app/flow/flow.h\"\n")
file(WRITE ${WORK}/tools/query/fine.cc "#include \"formats/pen_session/session.h\"\n")
# sd_notify belongs to firmware_app/service/ alone, not even to the rest of the kiosk.
file(WRITE ${WORK}/firmware_app/sdl/planted_notify.cc "#include <systemd/sd-daemon.h>\n")
file(WRITE ${WORK}/firmware_app/service/fine_notify.cc "#include <systemd/sd-daemon.h>\n")

execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${WORK} -P ${CHECKER}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the checker passed a tree with planted wrong-way includes:\n${all}")
endif()
foreach(expected
        "firmware_app/app/planted.cc:3: includes tools/builder/build_bundle.h"
        "core/sketch/planted.h:2: includes SDL2/SDL.h"
        "formats/pen_session/planted.h:1: includes firmware_app/flow/flow.h"
        "firmware_app/sdl/planted_notify.cc:1: includes systemd/sd-daemon.h"
        "4 wrong-way include")
  string(FIND "${all}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected \"${expected}\" in the checker's output:\n${all}")
  endif()
endforeach()
foreach(fine tools/query/fine.cc firmware_app/service/fine_notify.cc)
  string(FIND "${all}" "${fine}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${fine} includes what its floor may, but the checker blamed it:\n${all}")
  endif()
endforeach()

file(REMOVE ${WORK}/firmware_app/app/planted.cc ${WORK}/core/sketch/planted.h
     ${WORK}/formats/pen_session/planted.h ${WORK}/firmware_app/sdl/planted_notify.cc)
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${WORK} -P ${CHECKER}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the checker failed a clean tree:\n${out}${err}")
endif()
