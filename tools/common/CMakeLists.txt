# What pbvr's programs share (pbvr-render, pbvr-convert, pbvr-view, the benchmarks): the
# command line on CLI11, the stats and the view settings file as JSON on
# nlohmann-json, and the TF design both programs build tables from. The library
# itself links neither.
add_library(pbvr_tool_support STATIC command_line.cpp stats_json.cpp tf_design.cpp view_settings.cpp)
target_include_directories(pbvr_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_tool_support PUBLIC pbvr CLI11::CLI11
                      PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(pbvr_tool_support PRIVATE -Wall -Wextra -Wpedantic)
