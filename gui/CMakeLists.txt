# gui/: pbvr-view, a GLFW + Dear ImGui viewer, and the coupled mode's LiveView
# (gui/README.md). Debian 12: libglfw3-dev, libimgui-dev, libgl-dev.
find_package(OpenGL REQUIRED)
find_package(Threads REQUIRED)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_library(IMGUI_LIBRARY imgui)
# Debian's libimgui.a uses the system stb (imgui.pc: "Requires: stb").
find_library(STB_LIBRARY stb)
if(NOT IMGUI_INCLUDE_DIR OR NOT IMGUI_LIBRARY OR NOT STB_LIBRARY)
  message(FATAL_ERROR "PBVR_WITH_GUI is ON but Dear ImGui was not found (Debian: libimgui-dev, libstb-dev)")
endif()

# The UI logic without a window (camera control, TF editing and files, the
# histogram): unit-tested in gui/tests without a display.
add_library(pbvr_gui_logic STATIC src/histogram.cpp src/orbit_control.cpp src/tf_editor.cpp)
target_include_directories(pbvr_gui_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pbvr_gui_logic PUBLIC pbvr pbvr_tool_support)
target_compile_options(pbvr_gui_logic PRIVATE -Wall -Wextra -Wpedantic)

# Dear ImGui's GLFW and OpenGL 3 backends, compiled here (Debian ships their
# sources as examples only; third_party/imgui_backends/LICENSE.txt).
add_library(pbvr_imgui_backends STATIC third_party/imgui_backends/imgui_impl_glfw.cpp
                                       third_party/imgui_backends/imgui_impl_opengl3.cpp)
target_include_directories(pbvr_imgui_backends SYSTEM PUBLIC
                           ${CMAKE_CURRENT_SOURCE_DIR}/third_party/imgui_backends ${IMGUI_INCLUDE_DIR})
target_link_libraries(pbvr_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw OpenGL::GL
                      ${CMAKE_DL_LIBS})

# The window, the render thread, the panel and LiveView.
add_library(pbvr_gui STATIC
  src/gl_image.cpp
  src/live_view.cpp
  src/panel.cpp
  src/render_worker.cpp
  src/tf_widget.cpp
  src/viewer_app.cpp
  src/window.cpp
)
target_include_directories(pbvr_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pbvr_gui PUBLIC pbvr_gui_logic PRIVATE pbvr_imgui_backends
                      nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(pbvr_gui PRIVATE -Wall -Wextra -Wpedantic)
if(PBVR_WITH_CUDA)
  # CUDA-OpenGL interop: frames left in GPU memory reach the texture through a PBO.
  target_sources(pbvr_gui PRIVATE src/cuda_gl_image.cpp)
  target_compile_definitions(pbvr_gui PRIVATE PBVR_GUI_CUDA_INTEROP)
  target_link_libraries(pbvr_gui PRIVATE CUDA::cudart_static)
endif()

add_executable(pbvr-view viewer/main.cpp viewer/viewer_options.cpp)
target_include_directories(pbvr-view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pbvr-view PRIVATE pbvr_gui pbvr_render_input)
target_compile_options(pbvr-view PRIVATE -Wall -Wextra -Wpedantic)

if(PBVR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
