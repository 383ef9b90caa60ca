# tools/common serves every program; pbvr-render is always built, so its
# folder brings it in (targets resolve across folders at generate time).
add_subdirectory(${PROJECT_SOURCE_DIR}/tools/common ${PROJECT_BINARY_DIR}/tools/common)

add_executable(pbvr-render main.cpp mesh_input.cpp options.cpp)
target_link_libraries(pbvr-render PRIVATE pbvr pbvr_tool_support)
target_compile_options(pbvr-render PRIVATE -Wall -Wextra -Wpedantic)
if(PBVR_WITH_VTK)
  target_sources(pbvr-render PRIVATE vtk_input.cpp)
  target_link_libraries(pbvr-render PRIVATE pbvr_vtk)
else()
  target_sources(pbvr-render PRIVATE vtk_input_absent.cpp)
endif()
