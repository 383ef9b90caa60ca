// pbvr::vtk: VTK files to pbvr meshes, and pbvr meshes to .vtu.
//
// The files are read by VTK's own readers, chosen by suffix (case-insensitive):
//   .vtu                XML unstructured grid (vtkXMLUnstructuredGridReader)
//   .pvtu               parallel XML, its pieces appended (vtkXMLPUnstructuredGridReader)
//   .vtk                legacy; must hold an UNSTRUCTURED_GRID (vtkUnstructuredGridReader)
//   .ex2 .exo .e .exii  Exodus II, first time step, every element block and every
//                       nodal and element result array (vtkExodusIIReader)
// VTK's error and warning messages never reach the terminal: while a file is
// read or written they are collected, and a failure becomes one FileError that
// names the file. Reads and writes through these functions are serialized by a
// lock (VTK's message window is process-wide).
#pragma once

#include <string>
#include <string_view>

#include <vtkDataObject.h>
#include <vtkSmartPointer.h>

#include "pbvr/mesh.hpp"
#include "pbvr/vtk/convert.hpp"

namespace pbvr::vtk {

/// True when `path` ends in a suffix listed above.
bool isVtkFile(std::string_view path);

/// The dataset as VTK's reader returns it: a vtkUnstructuredGrid, or a
/// vtkMultiBlockDataSet for Exodus. Throws FileError naming the file when it is
/// missing, has an unknown suffix, is not what its suffix says, is truncated or
/// (legacy) holds another dataset type.
vtkSmartPointer<vtkDataObject> readDataObject(const std::string& path);

/// readDataObject + fromVtk: the view points into the grid the reader made.
/// Errors of fromVtk come with the file name in front.
VtkTetMesh readVtkTetMesh(const std::string& path, const ConvertOptions& options = {});

/// readVtkTetMesh, copied into an owning double mesh.
TetMesh readMesh(const std::string& path, const ConvertOptions& options = {});

/// Writes VTK XML (.vtu, binary, zlib-compressed): VTK_TETRA cells and every
/// field as a point array, float or double as in the view. Throws
/// InvalidMeshError for a view validateMesh rejects, before creating the file,
/// and FileError when the file cannot be written.
void writeVtu(const std::string& path, const TetMeshView& mesh);
void writeVtu(const std::string& path, const TetMesh& mesh);

}  // namespace pbvr::vtk
