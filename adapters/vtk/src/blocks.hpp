// The unstructured grids inside a VTK data object, and what their cells are.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include "cell_split.hpp"

class vtkDataObject;

namespace pbvr::vtk::detail {

/// A grid with 3D cells, and where its points and cells start in the merged mesh.
struct Block {
  vtkUnstructuredGrid* grid = nullptr;
  std::int64_t pointOffset = 0;
  std::int64_t cellOffset = 0;
};

/// The grid itself, or the non-empty leaves of a composite in traversal order.
/// Throws InvalidArgumentError for null, another type, or a leaf that is not
/// a vtkUnstructuredGrid.
std::vector<vtkUnstructuredGrid*> collectGrids(vtkDataObject* data);

struct CellCensus {
  std::map<int, std::int64_t> byType;
  std::array<std::int64_t, 3> byDimension{};  // 0D, 1D and 2D cells
  std::int64_t unsupported3D = 0;
  std::int64_t splittable = 0;      // 3D cells with a split
  std::int64_t tetsIfDistinct = 0;  // their tets when no cell repeats a point
};
CellCensus countCells(vtkUnstructuredGrid* grid);

/// The blocks with 3D cells among `grids`, with their offsets.
std::vector<Block> blocksWith3DCells(const std::vector<vtkUnstructuredGrid*>& grids);

/// The block whose points (cells) contain merged index `point` (`cell`).
const Block& blockOfPoint(const std::vector<Block>& blocks, std::int64_t point);
const Block& blockOfCell(const std::vector<Block>& blocks, std::int64_t cell);

/// Calls visit(cellId, points, count) for every cell of `grid` that is split
/// into tets, with the points its tets use (the corners; a polyhedron's points).
template <typename Visit>
void forEachSplitCell(vtkUnstructuredGrid* grid, Visit&& visit) {
  const unsigned char* types = grid->GetCellTypesArray()->GetPointer(0);
  auto cells = vtkSmartPointer<vtkCellArrayIterator>::Take(grid->GetCells()->NewIterator());
  vtkIdType cellId = 0;
  for (cells->GoToFirstCell(); !cells->IsDoneWithTraversal(); cells->GoToNextCell(), ++cellId) {
    const Shape shape = shapeOf(types[cellId]);
    if (shape == Shape::None) continue;
    vtkIdType count = 0;
    const vtkIdType* points = nullptr;
    cells->GetCurrentCell(count, points);
    visit(cellId, points,
          shape == Shape::Polyhedron ? static_cast<int>(count) : cornerCount(shape));
  }
}

}  // namespace pbvr::vtk::detail
