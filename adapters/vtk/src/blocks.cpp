#include "blocks.hpp"

#include <algorithm>
#include <string>

#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataObject.h>
#include <vtkGenericCell.h>
#include <vtkNew.h>

#include "pbvr/error.hpp"

namespace pbvr::vtk::detail {

std::vector<vtkUnstructuredGrid*> collectGrids(vtkDataObject* data) {
  if (data == nullptr) throw InvalidArgumentError("the VTK data object is null");
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) return {grid};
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
