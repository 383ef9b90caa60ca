add_executable(pbvr-convert main.cpp)
target_link_libraries(pbvr-convert PRIVATE pbvr_vtk pbvr_tool_support)
target_compile_options(pbvr-convert PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS pbvr-convert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
