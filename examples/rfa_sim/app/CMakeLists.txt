# pbvr-rfa: the RFA treatment, rendered in-situ (build/bin/pbvr-rfa). Its
# parts are a library (rfa_app) so that the tests run the same code.
add_library(rfa_app STATIC options.cpp cpu_run.cpp insitu_view.cpp png_writer.cpp vtu_writer.cpp
                           history.cpp)
target_include_directories(rfa_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rfa_app PUBLIC rfa_sim pbvr pbvr_tool_support nlohmann_json::nlohmann_json)
target_compile_options(rfa_app PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
if(PBVR_WITH_GUI)
  # pbvr-rfa --gui: pbvr-view's window (gui/ is added after this folder).
  target_sources(rfa_app PRIVATE live_window.cpp)
  target_link_libraries(rfa_app PUBLIC pbvr_gui)
else()
  target_sources(rfa_app PRIVATE live_window_absent.cpp)
endif()
if(PBVR_WITH_CUDA)
  # cuSPARSE is linked as a shared library (this toolkit ships no static
  # one); the GPU machine's toolkit provides it, found through the rpath.
  target_sources(rfa_app PRIVATE gpu/gpu_run.cu gpu/device_cg.cu gpu/heat_stepper.cu)
  target_include_directories(rfa_app PUBLIC gpu)
  target_link_libraries(rfa_app PUBLIC CUDA::cudart_static CUDA::cusparse)
  target_compile_definitions(rfa_app PUBLIC RFA_HAVE_CUDA=1)
else()
  target_sources(rfa_app PRIVATE gpu_run_absent.cpp)
endif()

add_executable(pbvr-rfa main.cpp)
target_link_libraries(pbvr-rfa PRIVATE rfa_app)
target_compile_options(pbvr-rfa PRIVATE -Wall -Wextra -Wpedantic)
if(TARGET rfa_mesher)
  target_link_libraries(pbvr-rfa PRIVATE rfa_mesher)
endif()
if(PBVR_WITH_CUDA)
  set_target_properties(pbvr-rfa PROPERTIES BUILD_RPATH "\$ORIGIN;${CUDAToolkit_LIBRARY_DIR}")
endif()

if(PBVR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
