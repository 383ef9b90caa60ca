// Test helpers: facts about a VTK grid computed from VTK's own cell
// definitions (vtkCell::GetFace), independently of the adapter's tables.
#pragma once

#include <cstdint>
#include <vector>

#include <vtkDataObject.h>

#include "pbvr/mesh.hpp"

namespace pbvr::test {

struct SourceFacts {
  std::int64_t cells3D = 0;
  /// Tets the documented split yields: per cell type for cells with distinct
  /// corners, from the faces for collapsed cells and polyhedra.
  std::int64_t expectedTets = 0;
  /// Per 3D cell (numbered like VtkTetMesh::sourceCells): |volume| of the
  /// region bounded by its faces, each face fanned from its smallest point id
  /// (divergence theorem). This is the cell's volume for planar faces, and the
  /// volume the split must reproduce for warped ones.
  std::vector<double> boundedVolume;
  /// Per 3D cell: |volume| by vtkCellSizeFilter (VTK's own triangulation).
  std::vector<double> vtkVolume;
  /// Per 3D cell: a linear cell whose faces are all planar (to 1e-12 of their
  /// size): its volume is unambiguous.
  std::vector<bool> planar;
  /// Per 3D cell: its bounding box diagonal cubed (a scale for round-off).
  std::vector<double> scale;
  /// Triangles of the boundary: faces that belong to one 3D cell only, a face
  /// with k distinct corners counting k - 2.
  std::int64_t boundaryTriangles = 0;
};

/// Facts about the 3D cells of a vtkUnstructuredGrid or of a composite of them
/// (blocks without 3D cells skipped, as the adapter does).
SourceFacts analyzeSource(vtkDataObject* data);

/// Triangles of a tet mesh by the number of tets that share them (triangles
/// with a repeated point left out, each counted once per tet).
struct TriangleSharing {
  std::int64_t boundary = 0;    // in one tet
  std::int64_t interior = 0;    // in two
  std::int64_t overShared = 0;  // in three or more: a crack or an overlap
};
TriangleSharing triangleSharing(const TetMeshView& mesh);

/// Signed volume of tet `tet` (positive when p0 p1 p2 run counter-clockwise
/// seen from p3).
double signedTetVolume(const TetMeshView& mesh, std::int64_t tet);

}  // namespace pbvr::test
