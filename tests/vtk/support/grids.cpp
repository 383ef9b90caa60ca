#include "support/grids.hpp"

#include <cmath>
#include <numbers>

#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>

namespace pbvr::test {

vtkSmartPointer<vtkUnstructuredGrid> makeGrid(const std::vector<Point>& points,
                                              const std::vector<CellSpec>& cells,
                                              bool doublePoints) {
  auto vtkPointsOf = vtkSmartPointer<vtkPoints>::New();
  vtkPointsOf->SetDataType(doublePoints ? VTK_DOUBLE : VTK_FLOAT);
  for (const Point& p : points) vtkPointsOf->InsertNextPoint(p.data());
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(vtkPointsOf);
  for (const CellSpec& cell : cells)
    grid->InsertNextCell(cell.type, static_cast<vtkIdType>(cell.points.size()), cell.points.data());
  return grid;
}

namespace {

// A regular n-gon of circumradius 1 at height z, counter-clockwise seen from +z.
std::vector<Point> polygon(int n, double z) {
  std::vector<Point> points;
  for (int i = 0; i < n; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / n;
    points.push_back({std::cos(angle), std::sin(angle), z});
  }
  return points;
}

std::vector<Point> prism(int n) {
  std::vector<Point> points = polygon(n, 0.0);
  const std::vector<Point> top = polygon(n, 1.0);
  points.insert(points.end(), top.begin(), top.end());
  return points;
}

double polygonArea(int n) {
  return 0.5 * n * std::sin(2.0 * std::numbers::pi / n);
}

}  // namespace

const std::vector<ShapeSample>& linearShapes() {
  static const std::vector<ShapeSample> shapes = {
      {"tetra", VTK_TETRA, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 1.0 / 6.0, 1, 4},
      {"pyramid",
       VTK_PYRAMID,
       {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}},
       1.0 / 3.0,
       2,
       6},
      {"wedge",
       VTK_WEDGE,
       // VTK's wedge: (0, 1, 2) is outward, away from (3, 4, 5).
       {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 1}, {1, 0, 1}},
       0.5,
       3,
       8},
      {"hexahedron",
       VTK_HEXAHEDRON,
       {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
       1.0,
       6,
       12},
      {"voxel",
       VTK_VOXEL,
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}},
       1.0,
       6,
       12},
      {"pentagonal_prism", VTK_PENTAGONAL_PRISM, prism(5), polygonArea(5), 9, 16},
      {"hexagonal_prism", VTK_HEXAGONAL_PRISM, prism(6), polygonArea(6), 12, 20},
  };
  return shapes;
}

vtkSmartPointer<vtkUnstructuredGrid> renumbered(vtkUnstructuredGrid* grid,
                                                const std::vector<vtkIdType>& permutation) {
  std::vector<Point> points(static_cast<std::size_t>(grid->GetNumberOfPoints()));
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
    grid->GetPoint(p, points[permutation[p]].data());
  std::vector<CellSpec> cells;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, count, ids);
    CellSpec cell{grid->GetCellType(c), {}};
    for (vtkIdType i = 0; i < count; ++i) cell.points.push_back(permutation[ids[i]]);
    cells.push_back(cell);
  }
  return makeGrid(points, cells, grid->GetPoints()->GetDataType() == VTK_DOUBLE);
}

}  // namespace pbvr::test
