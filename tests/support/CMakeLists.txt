# SPDX-License-Identifier: MIT
# Shared test helpers. The allocation counter replaces operator new, so only the test programs
# that assert "no allocation" link it.
add_library(sketchmo_alloc_counter STATIC alloc_counter.cc)
target_include_directories(sketchmo_alloc_counter PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_alloc_counter PRIVATE sketchmo_warnings)

