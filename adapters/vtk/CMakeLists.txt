# The VTK adapter: the only part of pbvr that includes VTK headers.
add_library(pbvr_vtk STATIC
  src/array_info.cpp
  src/blocks.cpp
  src/cell_split.cpp
  src/convert.cpp
  src/field_selector.cpp
  src/legacy_cells.cpp
  src/netcdf_extent.cpp
  src/read_vtk_file.cpp
  src/vtk_messages.cpp
  src/write_vtu.cpp
  src/xml_appended.cpp
)
add_library(pbvr::vtk ALIAS pbvr_vtk)
target_include_directories(pbvr_vtk
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src
    # For allocation_failure.hpp: the library's one rule for turning a failed
    # host allocation into OutOfMemoryError (header-only, no VTK in it).
    ${PROJECT_SOURCE_DIR}/libpbvr/src)
target_compile_options(pbvr_vtk PRIVATE -Wall -Wextra -Wpedantic)
# The public header holds a vtkSmartPointer and names vtkDataObject.
target_link_libraries(pbvr_vtk
  PUBLIC pbvr VTK::CommonCore VTK::CommonDataModel
  PRIVATE VTK::CommonExecutionModel VTK::IOXML VTK::IOLegacy VTK::IOParallelXML VTK::IOExodus)
vtk_module_autoinit(TARGETS pbvr_vtk
  MODULES VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML
          VTK::IOLegacy VTK::IOParallelXML VTK::IOExodus)
