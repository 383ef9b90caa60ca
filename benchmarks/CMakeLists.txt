find_package(benchmark REQUIRED)

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE pbvr benchmark::benchmark)
if(PBVR_WITH_CUDA)
  # BM_InSituDeviceFrame allocates the solver's arrays in GPU memory itself.
  target_link_libraries(bench_render PRIVATE CUDA::cudart_static)
endif()
target_compile_options(bench_render PRIVATE -Wall -Wextra -Wpedantic)
# spx.inp lives beside the checkout; PBVR_DATA_DIR in the environment overrides it.
target_compile_definitions(bench_render PRIVATE
  PBVR_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# A reference frame takes seconds to minutes: a plain program, run once per case.
add_executable(bench_reference bench_reference.cpp)
target_link_libraries(bench_reference PRIVATE pbvr)
target_compile_options(bench_reference PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(bench_reference PRIVATE
  PBVR_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# Debian ships Google Benchmark only as a shared library, and the GPU machine has no
# copy of it: put the library next to the executable, under the name the loader looks
# for (its SONAME), and let the executable search its own folder first.
get_target_property(_pbvr_benchmark_library benchmark::benchmark LOCATION)
file(REAL_PATH "${_pbvr_benchmark_library}" _pbvr_benchmark_library)
execute_process(COMMAND readelf -d "${_pbvr_benchmark_library}"
                OUTPUT_VARIABLE _pbvr_benchmark_dynamic
                RESULT_VARIABLE _pbvr_readelf_result)
string(REGEX MATCH "Library soname: \\[([^]]+)\\]" _pbvr_soname_line "${_pbvr_benchmark_dynamic}")
if(NOT _pbvr_readelf_result EQUAL 0 OR NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "benchmarks: cannot read the SONAME of ${_pbvr_benchmark_library}")
endif()
set(_pbvr_benchmark_soname "${CMAKE_MATCH_1}")

set_target_properties(bench_render PROPERTIES BUILD_RPATH "$ORIGIN")
add_custom_command(TARGET bench_render POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_pbvr_benchmark_library}"
          "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${_pbvr_benchmark_soname}"
  COMMENT "Copying ${_pbvr_benchmark_soname} next to bench_render"
  VERBATIM)

# Run time against image error (plain executable: it writes a CSV, see README.md).
add_executable(bench_error_vs_time error_vs_time.cpp)
target_link_libraries(bench_error_vs_time PRIVATE pbvr pbvr_tool_support)
target_compile_options(bench_error_vs_time PRIVATE -Wall -Wextra -Wpedantic)

# Reading VTK files through the adapter: a separate executable, so that
# bench_render (which goes to the GPU machine) needs no VTK.
if(PBVR_WITH_VTK)
  add_executable(bench_vtk_read bench_vtk_read.cpp)
  target_link_libraries(bench_vtk_read PRIVATE pbvr_vtk benchmark::benchmark)
  target_compile_options(bench_vtk_read PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(bench_vtk_read PRIVATE
    PBVR_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set_target_properties(bench_vtk_read PROPERTIES BUILD_RPATH "$ORIGIN")
  # The VTK peers need VTK's rendering modules; builds without VTK never see them.
  add_subdirectory(vtk_peers)
endif()

# The GPU's own limits for each stage (memset, copy, 64-bit atomics, Philox,
# download), against which bench_render's stages are reported.
if(PBVR_WITH_CUDA)
  add_executable(bench_gpu_limits gpu_limits.cu)
  target_include_directories(bench_gpu_limits PRIVATE ${RANDOM123_INCLUDE_DIR})
  set_target_properties(bench_gpu_limits PROPERTIES CUDA_RUNTIME_LIBRARY Static)
  target_compile_options(bench_gpu_limits PRIVATE --expt-relaxed-constexpr)
endif()
