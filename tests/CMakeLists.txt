find_package(GTest REQUIRED)
include(GoogleTest)

# Real meshes live beside the checkout (../shared/data); PBVR_DATA_DIR in the
# environment overrides this at run time (the GPU machine carries a copy).
set(PBVR_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with spx.inp etc.")

# One binary: the backend-parameterised bodies (test_render*.cpp) run once per
# backend; CUDA instances report "skipped" where no GPU is present.
add_executable(pbvr_tests
  test_budget.cpp
  test_convergence.cpp
  test_cpu_binning.cpp
  test_cpu_simd.cpp
  test_emission.cpp
  test_error_estimate.cpp
  test_far_offset.cpp
  test_image_metrics.cpp
  test_insitu.cpp
  test_io.cpp
  test_mesh_generators.cpp
  test_mesh_validation.cpp
  test_numerical_extremes.cpp
  test_opacity_mode.cpp
  test_out_of_memory.cpp
  test_png.cpp
  test_poisson.cpp
  test_progressive.cpp
  test_projection.cpp
  test_reference.cpp
  test_reference_integrator.cpp
  test_region.cpp
  test_adaptive.cpp
  test_render.cpp
  test_render_cpu_vs_cuda.cpp
  test_sampling.cpp
  test_slot_counter.cpp
  test_superimpose.cpp
  test_thread_pool.cpp
  test_transfer_function.cpp
  test_work_skipping.cpp
  test_exact_sum.cpp
  test_keys.cpp
  stress/test_numerics_depth_keys.cpp
  stress/test_numerics_progressive.cpp
  stress/test_numerics_random_streams.cpp
  stress/test_stress_bad_values.cpp
  stress/test_stress_budget.cpp
  stress/test_stress_camera.cpp
  stress/test_stress_degenerate.cpp
  stress/test_stress_fields_and_tfs.cpp
  stress/test_stress_image_size.cpp
  stress/test_stress_large_counts.cpp
  stress/test_stress_scale.cpp
  support/allocation_limit.cpp
  support/test_data.cpp
)
target_include_directories(pbvr_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/libpbvr/src ${RANDOM123_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pbvr_tests PRIVATE PBVR_TEST_DATA_DIR="${PBVR_TEST_DATA_DIR}")
find_package(ZLIB REQUIRED)  # only to check the PNG writer's deflate stream
target_link_libraries(pbvr_tests PRIVATE pbvr GTest::gtest GTest::gtest_main ZLIB::ZLIB)
if(PBVR_WITH_CUDA)
  # Device memory from the test itself (cudaMalloc): the CUDA runtime's API.
  target_sources(pbvr_tests PRIVATE test_insitu_device.cpp)
  target_link_libraries(pbvr_tests PRIVATE CUDA::cudart_static)
endif()
gtest_discover_tests(pbvr_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# tools/common (the programs' command line and stats JSON): its own binary, so
# the library's tests link neither CLI11 nor nlohmann-json.
add_executable(pbvr_tool_tests tools/test_command_line.cpp tools/test_stats_json.cpp
                               tools/test_view_settings.cpp)
target_link_libraries(pbvr_tool_tests PRIVATE pbvr_tool_support nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
gtest_discover_tests(pbvr_tool_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(cli)
add_subdirectory(insitu)
add_subdirectory(fuzz)
if(PBVR_WITH_VTK)
  add_subdirectory(vtk)
endif()

# The committed .clang-format is the style: the sources must already match it.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE _pbvr_sources CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/libpbvr/*.hpp ${PROJECT_SOURCE_DIR}/libpbvr/*.cpp
       ${PROJECT_SOURCE_DIR}/libpbvr/*.cu ${PROJECT_SOURCE_DIR}/libpbvr/*.inl
       ${PROJECT_SOURCE_DIR}/libpbvr/*.h ${PROJECT_SOURCE_DIR}/tests/*.c
       ${PROJECT_SOURCE_DIR}/examples/*.c ${PROJECT_SOURCE_DIR}/examples/*.cpp
       ${PROJECT_SOURCE_DIR}/examples/*.cu
       ${PROJECT_SOURCE_DIR}/tests/*.hpp
       ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tools/*.hpp
       ${PROJECT_SOURCE_DIR}/tools/*.cpp ${PROJECT_SOURCE_DIR}/benchmarks/*.cpp
       ${PROJECT_SOURCE_DIR}/adapters/*.hpp ${PROJECT_SOURCE_DIR}/adapters/*.cpp
       ${PROJECT_SOURCE_DIR}/gui/include/*.hpp ${PROJECT_SOURCE_DIR}/gui/src/*.hpp
       ${PROJECT_SOURCE_DIR}/gui/src/*.cpp ${PROJECT_SOURCE_DIR}/gui/viewer/*.hpp
       ${PROJECT_SOURCE_DIR}/gui/viewer/*.cpp ${PROJECT_SOURCE_DIR}/gui/tests/*.cpp)
  add_test(NAME format COMMAND ${CLANG_FORMAT} --dry-run --Werror ${_pbvr_sources})
endif()

# find_package(pbvr) after install, from a separate project.
add_test(NAME install.find_package
         COMMAND ${CMAKE_COMMAND} -D BUILD_DIR=${PROJECT_BINARY_DIR}
                 -D SOURCE_DIR=${PROJECT_SOURCE_DIR} -D WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check
                 -D "GENERATOR=${CMAKE_GENERATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 300)
