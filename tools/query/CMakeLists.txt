# SPDX-License-Identifier: MIT
add_library(sketchmo_query_json STATIC query_json.cc)
target_include_directories(sketchmo_query_json PUBLIC ${SKETCHMO_SOURCE_DIR})
target_link_libraries(sketchmo_query_json PUBLIC sketchmo_retrieval nlohmann_json::nlohmann_json
                      PRIVATE sketchmo_sketch sketchmo_warnings)

add_executable(sketchmo-query sketchmo_query_main.cc)
target_link_libraries(sketchmo-query PRIVATE sketchmo_query_json CLI11::CLI11 sketchmo_warnings)
