find_package(Threads REQUIRED)

set(PBVR_HAVE_CUDA ${PBVR_WITH_CUDA})
configure_file(config.hpp.in ${PROJECT_BINARY_DIR}/generated/pbvr/config.hpp)

add_library(pbvr STATIC
  src/camera.cpp
  src/budget_inputs.cpp
  src/exact_sum.cpp
  src/expected_candidates.cpp
  src/frame_plan.cpp
  src/huge_pages.cpp
  src/image_metrics.cpp
  src/mesh.cpp
  src/mesh_generators.cpp
  src/progressive.cpp
  src/progressive_adaptive.cpp
  src/render_settings.cpp
  src/renderer.cpp
  src/renderer_keys.cpp
  src/scene.cpp
  src/insitu/insitu_context.cpp
  src/insitu/c_api.cpp
  src/insitu/time_budget.cpp
  src/stats.cpp
  src/transfer_function.cpp
  src/cpu/cpu_backend.cpp
  src/cpu/host_buffer.cpp
  src/cpu/cell_bounds.cpp
  src/cpu/thread_pool.cpp
  src/cpu/tile_bins.cpp
  src/cpu/simd_dispatch.cpp
  src/cpu/simd_sampling_avx512.cpp
  src/cpu/simd_sampling_avx2.cpp
  src/io/avs_ucd_reader.cpp
  src/io/pbvr_mesh_format.cpp
  src/io/pfm_format.cpp
  src/io/png_row_filter.cpp
  src/io/png_writer.cpp
  src/io/read_mesh.cpp
  src/reference/ray_integrator.cpp
  src/reference/reference_renderer.cpp
  src/reference/screen_bins.cpp
)
add_library(pbvr::pbvr ALIAS pbvr)
target_include_directories(pbvr
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src
)
target_compile_features(pbvr PUBLIC cxx_std_20)
target_compile_options(pbvr PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
target_link_libraries(pbvr PUBLIC Threads::Threads)
# The PNG writer deflates with zlib. PRIVATE: no pbvr header includes zlib.h,
# but a static pbvr still hands the link to its consumers, so the installed
# package config finds ZLIB too.
find_package(ZLIB REQUIRED)
target_link_libraries(pbvr PRIVATE ZLIB::ZLIB)
# The batched sampler must round as the scalar core code does (and as nvcc
# with --fmad=false does): no fused multiply-adds, even where the target has them.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/cpu/simd_sampling_avx512.cpp src/cpu/simd_sampling_avx2.cpp
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()

if(PBVR_WITH_CUDA)
  target_sources(pbvr PRIVATE src/cuda/cuda_backend.cu src/cuda/device_scene.cu)
  # --fmad=false: the per-particle arithmetic is written once for both
  # backends; without fused multiply-adds the GPU rounds exactly as the CPU
  # does, so both backends generate the same particles (tested).
  target_compile_options(pbvr PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false --expt-relaxed-constexpr -Xcompiler=-Wall>)
  set_target_properties(pbvr PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  target_link_libraries(pbvr PUBLIC CUDA::cudart_static)
else()
  target_sources(pbvr PRIVATE src/cuda/cuda_backend_absent.cpp src/device_scene_absent.cpp)
endif()
