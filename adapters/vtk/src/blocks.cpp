#include "blocks.hpp"

#include <algorithm>
#include <string>

#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataObject.h>
#include <vtkGenericCell.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>

#include "pbvr/error.hpp"

namespace pbvr::vtk::detail {
namespace {

[[noreturn]] void badCell(std::size_t block, vtkIdType cell, const std::string& what) {
  throw InvalidMeshError("block " + std::to_string(block) + ", cell " + std::to_string(cell) +
                         ": " + what);
}

// What the splitting reads of a grid, checked before it reads it: a file can
// give VTK any cell types, point counts and ids, and VTK's readers pass them
// on as they are (found by fuzzing: a hexahedron of 4 points).
void checkStructure(vtkUnstructuredGrid* grid, std::size_t block) {
  const vtkIdType cells = grid->GetNumberOfCells(), points = grid->GetNumberOfPoints();
  if (cells == 0) return;
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  if (types == nullptr || types->GetNumberOfValues() < cells || grid->GetCells() == nullptr ||
      grid->GetCells()->GetNumberOfCells() != cells)
    throw InvalidMeshError("block " + std::to_string(block) + ": the cell types do not match its " +
                           std::to_string(cells) + " cells");
  vtkIdTypeArray* faces = grid->GetFaces();
  vtkIdTypeArray* faceLocations = grid->GetFaceLocations();
  const auto inRange = [&](vtkIdType id) { return id >= 0 && id < points; };
  auto cell = vtkSmartPointer<vtkCellArrayIterator>::Take(grid->GetCells()->NewIterator());
  vtkIdType id = 0;
  for (cell->GoToFirstCell(); !cell->IsDoneWithTraversal(); cell->GoToNextCell(), ++id) {
    const Shape shape = shapeOf(types->GetValue(id));
    if (shape == Shape::None) continue;
    if (shape == Shape::Polyhedron) {
      // The face stream: a face count, then each face's size and ids.
      const vtkIdType at = faceLocations && id < faceLocations->GetNumberOfValues()
                               ? faceLocations->GetValue(id)
                               : -1;
      const vtkIdType end = faces ? faces->GetNumberOfValues() : 0;
      if (at < 0 || at >= end) badCell(block, id, "a polyhedron without faces");
      vtkIdType k = at;
      const vtkIdType faceCount = faces->GetValue(k++);
      for (vtkIdType f = 0; f < faceCount; ++f) {
        const vtkIdType size = k < end ? faces->GetValue(k++) : -1;
        if (size < 3 || size > end - k)
          badCell(block, id, "a polyhedron's face runs past its faces");
        for (vtkIdType i = 0; i < size; ++i)
          if (!inRange(faces->GetValue(k++))) badCell(block, id, "a face point out of range");
      }
      continue;
    }
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    cell->GetCurrentCell(count, ids);
    if (count < cornerCount(shape))
      badCell(block, id,
              "type " + std::to_string(types->GetValue(id)) + " needs " +
                  std::to_string(cornerCount(shape)) + " points, it has " + std::to_string(count));
    for (int i = 0; i < cornerCount(shape); ++i)
      if (!inRange(ids[i]))
        badCell(block, id,
                "point id " + std::to_string(ids[i]) + " is not one of the " +
                    std::to_string(points) + " points");
  }
}

}  // namespace

std::vector<vtkUnstructuredGrid*> collectGrids(vtkDataObject* data) {
  if (data == nullptr) throw InvalidArgumentError("the VTK data object is null");
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) {
    checkStructure(grid, 0);
    return {grid};
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(data);
  if (composite == nullptr) {
    throw InvalidArgumentError(std::string("a ") + data->GetClassName() +
                               " is neither a vtkUnstructuredGrid nor a composite of them");
  }
  std::vector<vtkUnstructuredGrid*> grids;
  auto leaf = vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
  leaf->SkipEmptyNodesOn();
  for (leaf->InitTraversal(); !leaf->IsDoneWithTraversal(); leaf->GoToNextItem()) {
    vtkDataObject* object = leaf->GetCurrentDataObject();
    auto* grid = vtkUnstructuredGrid::SafeDownCast(object);
    if (grid == nullptr) {
      throw InvalidArgumentError("block " + std::to_string(grids.size()) + " of the " +
                                 data->GetClassName() + " is a " + object->GetClassName() +
                                 ", not a vtkUnstructuredGrid");
    }
    checkStructure(grid, grids.size());
    grids.push_back(grid);
  }
  return grids;
}

CellCensus countCells(vtkUnstructuredGrid* grid) {
  CellCensus census;
  const vtkIdType cellCount = grid->GetNumberOfCells();
  if (cellCount == 0) return census;
  std::array<std::int64_t, 256> perType{};
  const unsigned char* types = grid->GetCellTypesArray()->GetPointer(0);
  for (vtkIdType c = 0; c < cellCount; ++c) ++perType[types[c]];
  vtkNew<vtkGenericCell> cell;
  for (int type = 0; type < 256; ++type) {
    const std::int64_t count = perType[type];
    if (count == 0) continue;
    census.byType[type] = count;
    const Shape shape = shapeOf(type);
    if (shape != Shape::None) {
      census.splittable += count;
      census.tetsIfDistinct += count * tetsPerCell(shape);
      continue;
    }
    cell->SetCellType(type);
    const int dimension = cell->GetCellDimension();
    if (dimension >= 0 && dimension < 3) {
      census.byDimension[dimension] += count;
    } else {
      census.unsupported3D += count;
    }
  }
  return census;
}

std::vector<Block> blocksWith3DCells(const std::vector<vtkUnstructuredGrid*>& grids) {
  std::vector<Block> blocks;
  std::int64_t pointOffset = 0, cellOffset = 0;
  for (vtkUnstructuredGrid* grid : grids) {
    if (countCells(grid).splittable == 0) continue;
    blocks.push_back({grid, pointOffset, cellOffset});
    pointOffset += grid->GetNumberOfPoints();
    cellOffset += grid->GetNumberOfCells();
  }
  return blocks;
}

namespace {
template <typename Offset>
const Block& blockAt(const std::vector<Block>& blocks, std::int64_t index, Offset offset) {
  const auto after =
      std::upper_bound(blocks.begin(), blocks.end(), index,
                       [&](std::int64_t i, const Block& b) { return i < offset(b); });
  return *(after - 1);
}
}  // namespace

const Block& blockOfPoint(const std::vector<Block>& blocks, std::int64_t point) {
  return blockAt(blocks, point, [](const Block& b) { return b.pointOffset; });
}

const Block& blockOfCell(const std::vector<Block>& blocks, std::int64_t cell) {
  return blockAt(blocks, cell, [](const Block& b) { return b.cellOffset; });
}

}  // namespace pbvr::vtk::detail
