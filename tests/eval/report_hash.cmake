# SPDX-License-Identifier: MIT
# cmake -DREPORT=report.md -DBUNDLE=bundle.sketchmo -DINSPECT=sketchmo-inspect -P report_hash.cmake
# Fails when the content hash that REPORT names for its bundle is not the hash of BUNDLE (built
# by the current builder from the same corpus): published figures must come from the build
# that the repository makes (issue 12).
foreach(var REPORT BUNDLE INSPECT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "report_hash.cmake: -D${var}=... is required")
  endif()
endforeach()

execute_process(COMMAND ${INSPECT} ${BUNDLE} OUTPUT_VARIABLE inspect RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sketchmo-inspect ${BUNDLE} failed (${rc}):\n${inspect}")
endif()
if(NOT inspect MATCHES "content_hash: ([0-9a-f]+) \\(matches\\)")
  message(FATAL_ERROR "sketchmo-inspect printed no matching content_hash:\n${inspect}")
endif()
set(built ${CMAKE_MATCH_1})

file(READ ${REPORT} report)
# The report's bundle line: "- bundle: ... content hash 0123456789abcdef)".
if(NOT report MATCHES "- bundle: [^\n]*content hash ([0-9a-f]+)")
  message(FATAL_ERROR "${REPORT}: names no bundle content hash")
endif()
set(named ${CMAKE_MATCH_1})
if(NOT named STREQUAL built)
  set(how "")
  if(report MATCHES "Regenerate[^\n]*\n\n    ([^\n]+)")
    set(how "\nRegenerate it from the repository root:\n    ${CMAKE_MATCH_1}")
  endif()
  message(FATAL_ERROR "${REPORT} names bundle content hash ${named}; the current builder makes "
                      "${built}: the report's figures come from another build.${how}")
endif()
message(STATUS "report bundle content hash ${named} is the current build's")
