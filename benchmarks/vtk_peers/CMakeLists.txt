# bench_vtk_peers: the VTK 9 unstructured-grid volume mappers on pbvr's scenes,
# timed, with lossless images for their error against pbvr's reference. Only
# the top level's PBVR_WITH_VTK brings this folder in; the rendering modules
# are required here, not by the rest of the build.
find_package(VTK 9 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOLegacy FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2)

# The top level's find_package(VTK) already imported every VTK target, in its
# own directory; this call only finds their dependencies (X11::X11,
# GLEW::GLEW, ...), as targets visible in this directory alone, so the top
# level's VTK targets cannot resolve them at generate time. Make them global.
get_directory_property(_pbvr_peers_imported IMPORTED_TARGETS)
foreach(_pbvr_target IN LISTS _pbvr_peers_imported)
  get_target_property(_pbvr_global ${_pbvr_target} IMPORTED_GLOBAL)
  if(NOT _pbvr_global)
    set_target_properties(${_pbvr_target} PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
endforeach()

add_executable(bench_vtk_peers main.cpp options.cpp vtk_scene.cpp)
target_link_libraries(bench_vtk_peers PRIVATE pbvr pbvr_tool_support ${VTK_LIBRARIES})
target_compile_options(bench_vtk_peers PRIVATE -Wall -Wextra -Wpedantic)
# The object factories (the OpenGL render window, the OpenGL PT mapper) are
# registered by VTK's generated initialisers, not by linking alone.
vtk_module_autoinit(TARGETS bench_vtk_peers MODULES ${VTK_LIBRARIES})
