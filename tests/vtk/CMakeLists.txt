# The VTK adapter's tests: a binary of their own, so that pbvr_tests (which runs
# on the GPU machine, where there is no VTK) never links VTK.
add_executable(pbvr_vtk_tests
  test_cell_types.cpp
  test_data_files.cpp
  test_fields.cpp
  test_legacy_cells.cpp
  test_vtk_io.cpp
  support/grids.cpp
  support/source_cells.cpp
  ../support/allocation_limit.cpp
  ../support/test_data.cpp
)
target_include_directories(pbvr_vtk_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
                                                   ${PROJECT_SOURCE_DIR}/adapters/vtk/src)
target_compile_definitions(pbvr_vtk_tests PRIVATE PBVR_TEST_DATA_DIR="${PBVR_TEST_DATA_DIR}"
                                                  PBVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(pbvr_vtk_tests PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(pbvr_vtk_tests PRIVATE pbvr_vtk VTK::FiltersVerdict VTK::CommonExecutionModel
                                             GTest::gtest GTest::gtest_main)
gtest_discover_tests(pbvr_vtk_tests TEST_PREFIX vtk. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
