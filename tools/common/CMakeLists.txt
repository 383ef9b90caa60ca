# What pbvr's programs share (pbvr-render, pbvr-convert, the benchmarks): the
# command line on CLI11 and the stats as JSON on nlohmann-json. The library
# itself links neither.
add_library(pbvr_tool_support STATIC command_line.cpp stats_json.cpp)
target_include_directories(pbvr_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_tool_support PUBLIC pbvr CLI11::CLI11
                      PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(pbvr_tool_support PRIVATE -Wall -Wextra -Wpedantic)
