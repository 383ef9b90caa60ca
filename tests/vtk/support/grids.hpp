// Test helpers: small vtkUnstructuredGrids built by hand.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <vtkCellData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

namespace pbvr::test {

using Point = std::array<double, 3>;

struct CellSpec {
  int type;
  std::vector<vtkIdType> points;
};

/// A grid of `points` (float unless `doublePoints`) and `cells`.
vtkSmartPointer<vtkUnstructuredGrid> makeGrid(const std::vector<Point>& points,
                                              const std::vector<CellSpec>& cells,
                                              bool doublePoints = false);

/// One positively oriented cell of a linear 3D type, its points numbered
/// 0..n-1 in VTK's order, and its exact volume.
struct ShapeSample {
  const char* name;
  int type;
  std::vector<Point> points;
  double volume;
  int tets;               // the documented split
  int boundaryTriangles;  // its faces, a k-gon counting k - 2
};
const std::vector<ShapeSample>& linearShapes();

/// `grid` with its points renumbered: new id of old point p is permutation[p].
vtkSmartPointer<vtkUnstructuredGrid> renumbered(vtkUnstructuredGrid* grid,
                                                const std::vector<vtkIdType>& permutation);

/// Adds an array `name` of type Array (vtkFloatArray, vtkIntArray, ...) with
/// `components` components to the point data (or cell data), value f(i, c).
template <typename Array, typename F>
Array* addArray(vtkUnstructuredGrid* grid, bool cellData, const char* name, int components, F f) {
  auto array = vtkSmartPointer<Array>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  const vtkIdType count = cellData ? grid->GetNumberOfCells() : grid->GetNumberOfPoints();
  array->SetNumberOfTuples(count);
  for (vtkIdType i = 0; i < count; ++i)
    for (int c = 0; c < components; ++c) array->SetComponent(i, c, f(i, c));
  if (cellData) {
    grid->GetCellData()->AddArray(array);
  } else {
    grid->GetPointData()->AddArray(array);
  }
  return array;
}

}  // namespace pbvr::test
