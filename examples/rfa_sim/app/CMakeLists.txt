# pbvr-rfa: the RFA treatment, rendered in-situ (build/bin/pbvr-rfa).
add_executable(pbvr-rfa main.cpp options.cpp cpu_run.cpp insitu_view.cpp vtu_writer.cpp
                        history.cpp)
target_link_libraries(pbvr-rfa PRIVATE rfa_sim pbvr pbvr_tool_support nlohmann_json::nlohmann_json)
target_compile_options(pbvr-rfa PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
if(TARGET rfa_mesher)
  target_link_libraries(pbvr-rfa PRIVATE rfa_mesher)
endif()
if(PBVR_WITH_CUDA)
  # cuSPARSE is linked as a shared library (the toolkit ships no static one
  # here); the GPU machine's toolkit provides it, found through the rpath.
  target_sources(pbvr-rfa PRIVATE gpu/gpu_run.cu gpu/device_cg.cu gpu/heat_stepper.cu)
  target_include_directories(pbvr-rfa PRIVATE gpu ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pbvr-rfa PRIVATE CUDA::cudart_static CUDA::cusparse)
  set_target_properties(pbvr-rfa PROPERTIES BUILD_RPATH "\$ORIGIN;${CUDAToolkit_LIBRARY_DIR}"
                                             INSTALL_RPATH "\$ORIGIN;${CUDAToolkit_LIBRARY_DIR}")
else()
  target_sources(pbvr-rfa PRIVATE gpu_run_absent.cpp)
endif()
