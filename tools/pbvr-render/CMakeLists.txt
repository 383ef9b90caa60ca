# tools/common serves every program; pbvr-render is always built, so its
# folder brings it in (targets resolve across folders at generate time).
add_subdirectory(${PROJECT_SOURCE_DIR}/tools/common ${PROJECT_BINARY_DIR}/tools/common)

# The command line and what it resolves into (mesh, field, TF, range): a
# library, so that pbvr-view reads meshes and resolves options as pbvr-render does.
add_library(pbvr_render_input STATIC camera_input.cpp display_wall.cpp mesh_input.cpp options.cpp
                                     scene_input.cpp)
target_include_directories(pbvr_render_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_render_input PUBLIC pbvr pbvr_tool_support)
target_compile_options(pbvr_render_input PRIVATE -Wall -Wextra -Wpedantic)
if(PBVR_WITH_VTK)
  target_sources(pbvr_render_input PRIVATE vtk_input.cpp)
  target_link_libraries(pbvr_render_input PRIVATE pbvr_vtk)
else()
  target_sources(pbvr_render_input PRIVATE vtk_input_absent.cpp)
endif()

# Under mpirun each rank renders a part of the mesh (distributed_render.hpp).
add_executable(pbvr-render main.cpp image_output.cpp launcher_environment.cpp)
target_link_libraries(pbvr-render PRIVATE pbvr_render_input)
if(PBVR_WITH_MPI)
  target_sources(pbvr-render PRIVATE distributed_render.cpp)
  target_link_libraries(pbvr-render PRIVATE pbvr_mpi)
else()
  target_sources(pbvr-render PRIVATE distributed_render_absent.cpp)
endif()
target_compile_options(pbvr-render PRIVATE -Wall -Wextra -Wpedantic)
