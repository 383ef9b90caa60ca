// The split of VTK's 3D cells into tetrahedra ("star from the smallest point").
//
// Every polygonal face is triangulated as a fan from its smallest global point
// id; a cell becomes the cone from its own smallest point over the triangles of
// the faces that do not contain that point. Two cells that share a face see the
// same point ids on it, hence split it the same way: the result has no cracks,
// needs no added points and depends only on the ids (see README.md).
#pragma once

#include <cstdint>
#include <vector>

#include <vtkType.h>

namespace pbvr::vtk::detail {

/// The linear shape a VTK cell type is split as. Quadratic and higher-order
/// cells list their corners first, in the order of their linear shape.
enum class Shape {
  None,  // not a 3D cell this adapter splits
  Tetra,
  Pyramid,
  Wedge,
  Hexahedron,
  Voxel,
  PentagonalPrism,
  HexagonalPrism,
  Polyhedron,  // faces from the grid's face stream
};

Shape shapeOf(int vtkCellType);
/// Number of corner points read from the cell's point list (0 for Polyhedron).
int cornerCount(Shape shape);
/// Tets one cell yields when its corner ids are distinct (not for Polyhedron):
/// tetra 1, pyramid 2, wedge 3, hexahedron and voxel 6, pentagonal prism 9,
/// hexagonal prism 12.
int tetsPerCell(Shape shape);

/// Appends tets (4 point ids each) for one cell at a time.
class CellSplitter {
 public:
  explicit CellSplitter(std::vector<std::int64_t>& tets) : tets_(tets) {}

  /// `ids`: the cell's first cornerCount(shape) point ids in VTK order, plus
  /// `offset` (the block's first point in the merged mesh). A tetra is kept as
  /// it is; every other shape is split as the header describes. Returns the
  /// number of tets appended.
  int split(Shape shape, const vtkIdType* ids, std::int64_t offset);
  /// A polyhedron from VTK's face stream: `faceCount` faces, each its point
  /// count followed by its point ids.
  int splitPolyhedron(const vtkIdType* faceStream, vtkIdType faceCount, std::int64_t offset);

  /// Tets left out so far because their vertices would repeat.
  std::int64_t collapsedSkipped() const { return collapsed_; }

 private:
  // Appends the tets between `apex` and the fan of the face `face[0..size)`.
  int coneOverFace(const std::int64_t* face, int size, std::int64_t apex);

  std::vector<std::int64_t>& tets_;
  std::vector<std::int64_t> face_;  // scratch for polyhedron faces
  std::int64_t collapsed_ = 0;
};

}  // namespace pbvr::vtk::detail
