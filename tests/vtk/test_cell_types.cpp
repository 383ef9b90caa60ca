// The split of hand-built cells: every linear 3D type under every numbering
// of its points, neighbours sharing faces, collapsed, quadratic and
// polyhedral cells, lower-dimensional cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkIdList.h>
#include <vtkNew.h>

#include "pbvr/error.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"
#include "support/grids.hpp"
#include "support/source_cells.hpp"
#include "support/test_data.hpp"

namespace {

using pbvr::test::CellSpec;
using pbvr::test::Point;
using pbvr::test::ShapeSample;

double totalVolume(const pbvr::TetMeshView& view, std::int64_t* negative = nullptr) {
  double total = 0.0;
  for (std::int64_t t = 0; t < view.tets.cellCount; ++t) {
    const double volume = pbvr::test::signedTetVolume(view, t);
    if (negative != nullptr && volume < 0.0) ++*negative;
    total += std::abs(volume);
  }
  return total;
}

// Permutations of 0..n-1: the identity, the reversal, then random ones.
std::vector<std::vector<vtkIdType>> numberings(std::size_t n, int randomCount) {
  std::vector<vtkIdType> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  std::vector<std::vector<vtkIdType>> all = {identity, {identity.rbegin(), identity.rend()}};
  std::mt19937 random(12345);
  for (int i = 0; i < randomCount; ++i) {
    std::shuffle(identity.begin(), identity.end(), random);
    all.push_back(identity);
  }
  return all;
}

}  // namespace

namespace pbvr::test {
void PrintTo(const ShapeSample& shape, std::ostream* out) {
  *out << shape.name;
}
}  // namespace pbvr::test

namespace {

class LinearShapes : public testing::TestWithParam<ShapeSample> {};

TEST_P(LinearShapes, EveryNumberingSplitsIntoPositiveTetsOfTheCellsVolume) {
  const ShapeSample& shape = GetParam();
  std::vector<vtkIdType> ids(shape.points.size());
  std::iota(ids.begin(), ids.end(), 0);
  const auto cell = pbvr::test::makeGrid(shape.points, {{shape.type, ids}}, true);
  // Each numbering puts the smallest point elsewhere: a different split.
  for (const std::vector<vtkIdType>& numbering : numberings(ids.size(), 40)) {
    const auto grid = pbvr::test::renumbered(cell, numbering);
    const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
    const pbvr::TetMeshView& view = mesh.view();
    ASSERT_EQ(view.tets.cellCount, shape.tets);
    std::int64_t negative = 0;
    EXPECT_NEAR(totalVolume(view, &negative), shape.volume, 1e-12);
    EXPECT_EQ(negative, 0) << "tets keep the cell's orientation";
    EXPECT_EQ(mesh.report().negativeTets, 0);
    EXPECT_EQ(mesh.report().degenerateTets, 0);
    const pbvr::test::TriangleSharing sharing = pbvr::test::triangleSharing(view);
    EXPECT_EQ(sharing.boundary, shape.boundaryTriangles);
    EXPECT_EQ(sharing.overShared, 0);
  }
}

TEST_P(LinearShapes, CountsTheCellByType) {
  const ShapeSample& shape = GetParam();
  std::vector<vtkIdType> ids(shape.points.size());
  std::iota(ids.begin(), ids.end(), 0);
  const pbvr::vtk::VtkTetMesh mesh =
      pbvr::vtk::fromVtk(pbvr::test::makeGrid(shape.points, {{shape.type, ids}}));
  const pbvr::vtk::ConversionReport& report = mesh.report();
  EXPECT_EQ(report.cellsByType.at(shape.type), 1);
  EXPECT_EQ(report.cells3D, 1);
  EXPECT_EQ(report.tets, shape.tets);
  EXPECT_EQ(report.ignored0D + report.ignored1D + report.ignored2D, 0);
}

INSTANTIATE_TEST_SUITE_P(, LinearShapes, testing::ValuesIn(pbvr::test::linearShapes()),
                         [](const testing::TestParamInfo<ShapeSample>& info) {
                           return std::string(info.param.name);
                         });

// Two unit cubes sharing the face x = 1, listed with different local
// numberings; under many global numberings the shared face splits alike.
TEST(CellSplit, NeighbouringHexahedraSplitTheirSharedFaceAlike) {
  const std::vector<Point> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                                     {2, 0, 0}, {2, 1, 0}, {2, 1, 1}, {2, 0, 1}};
  // The second cube starts at a different corner (rotated about x).
  const auto grid = pbvr::test::makeGrid(points, {{VTK_HEXAHEDRON, {0, 1, 2, 3, 4, 5, 6, 7}},
                                                  {VTK_HEXAHEDRON, {5, 11, 8, 1, 6, 10, 9, 2}}});
  for (const std::vector<vtkIdType>& numbering : numberings(points.size(), 200)) {
    const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(pbvr::test::renumbered(grid, numbering));
    const pbvr::test::TriangleSharing sharing = pbvr::test::triangleSharing(mesh.view());
    ASSERT_EQ(mesh.view().tets.cellCount, 12);
    // 10 outer faces, 2 triangles each; the shared face's 2 triangles are interior.
    ASSERT_EQ(sharing.boundary, 20);
    ASSERT_EQ(sharing.overShared, 0);
    ASSERT_NEAR(totalVolume(mesh.view()), 2.0, 1e-12);
  }
}

// A hexahedron with a pyramid on its top, a wedge on its side and a
// pentagonal prism-shaped neighbour: every quad face between different types.
TEST(CellSplit, MixedNeighboursHaveNoCracks) {
  const std::vector<Point> points = {{0, 0, 0},     {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1},     {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                                     {0.5, 0.5, 2}, {2, 0, 0}, {2, 0, 1}};
  const auto grid = pbvr::test::makeGrid(points, {{VTK_HEXAHEDRON, {0, 1, 2, 3, 4, 5, 6, 7}},
                                                  {VTK_PYRAMID, {4, 5, 6, 7, 8}},
                                                  // (1, 2, 9) outward, away from (5, 6, 10)
                                                  {VTK_WEDGE, {1, 2, 9, 5, 6, 10}}});
  for (const std::vector<vtkIdType>& numbering : numberings(points.size(), 200)) {
    const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(pbvr::test::renumbered(grid, numbering));
    ASSERT_EQ(mesh.view().tets.cellCount, 6 + 2 + 3);
    const pbvr::test::TriangleSharing sharing = pbvr::test::triangleSharing(mesh.view());
    // Boundary: hexahedron 4 quads, pyramid 4 triangles, wedge 2 triangles + 2 quads.
    ASSERT_EQ(sharing.boundary, 8 + 4 + 2 + 4);
    ASSERT_EQ(sharing.overShared, 0);
    ASSERT_NEAR(totalVolume(mesh.view()), 1.0 + 1.0 / 3.0 + 0.5, 1e-12);
  }
}

// A wedge written as a hexahedron with its last points repeated, as meshers do.
TEST(CellSplit, CollapsedHexahedronSplitsAsItsShape) {
  const std::vector<Point> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  for (const std::vector<vtkIdType>& numbering : numberings(points.size(), 30)) {
    const auto grid = pbvr::test::renumbered(
        pbvr::test::makeGrid(points, {{VTK_HEXAHEDRON, {0, 1, 2, 2, 3, 4, 5, 5}}}), numbering);
    const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
    EXPECT_NEAR(totalVolume(mesh.view()), 0.5, 1e-12);
    EXPECT_EQ(mesh.report().degenerateTets, 0);
    EXPECT_EQ(pbvr::test::triangleSharing(mesh.view()).overShared, 0);
  }
}

TEST(CellSplit, PolyhedronSplitsByItsFaces) {
  const std::vector<Point> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  // A unit cube as VTK_POLYHEDRON: face stream of 6 outward quads.
  const vtkIdType faceStream[] = {4, 0, 3, 2, 1, 4, 4, 5, 6, 7, 4, 0, 1, 5, 4,
                                  4, 1, 2, 6, 5, 4, 2, 3, 7, 6, 4, 3, 0, 4, 7};
  auto grid = pbvr::test::makeGrid(points, {});
  const vtkIdType ids[] = {0, 1, 2, 3, 4, 5, 6, 7};
  grid->InsertNextCell(VTK_POLYHEDRON, 8, ids, 6, faceStream);
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
  EXPECT_EQ(mesh.view().tets.cellCount, 6);  // 3 quads away from point 0
  EXPECT_NEAR(totalVolume(mesh.view()), 1.0, 1e-12);
  EXPECT_EQ(pbvr::test::triangleSharing(mesh.view()).boundary, 12);
}

TEST(CellSplit, QuadraticTetraBecomesItsCornerTet) {
  const vtkSmartPointer<vtkDataObject> data =
      pbvr::vtk::readDataObject(pbvr::test::dataFile("quadraticTetra01.vtu"));
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  vtkIdType tetra = 0;
  while (grid->GetCellType(tetra) != VTK_QUADRATIC_TETRA) ++tetra;
  vtkNew<vtkIdList> ids;
  grid->GetCellPoints(tetra, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 10);
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(data);
  ASSERT_EQ(mesh.view().tets.cellCount, 1);
  for (int corner = 0; corner < 4; ++corner)
    EXPECT_EQ(mesh.view().tets.index(0, corner), ids->GetId(corner));
  EXPECT_EQ(mesh.report().ignored2D, 2);  // its two quadratic triangles
}

TEST(CellSplit, MixedDimensionsKeepTheirThreeDimensionalCells) {
  const pbvr::vtk::VtkTetMesh mesh =
      pbvr::vtk::fromVtk(pbvr::vtk::readDataObject(pbvr::test::dataFile("uGridEx.vtk")));
  const pbvr::vtk::ConversionReport& report = mesh.report();
  EXPECT_EQ(report.cellsByType.at(VTK_HEXAHEDRON), 2);
  EXPECT_EQ(report.cellsByType.at(VTK_TETRA), 2);
  EXPECT_EQ(report.cells3D, 4);
  EXPECT_EQ(report.tets, 2 * 6 + 2);
  EXPECT_EQ(report.ignored0D, 1);  // a vertex
  EXPECT_EQ(report.ignored1D, 2);  // two lines
  EXPECT_EQ(report.ignored2D, 5);  // triangles, a strip, a polygon, a quad
}

TEST(CellSplit, AGridWithoutThreeDimensionalCellsIsAnError) {
  const auto grid = pbvr::test::makeGrid(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}},
      {{VTK_TRIANGLE, {0, 1, 2}}, {VTK_QUAD, {0, 1, 3, 2}}, {VTK_LINE, {0, 3}}, {VTK_VERTEX, {1}}});
  try {
    pbvr::vtk::fromVtk(grid);
    FAIL() << "no error";
  } catch (const pbvr::InvalidMeshError& error) {
    EXPECT_STREQ(error.what(), "the grid has no 3D cells (2 2D, 1 1D, 1 0D cells ignored)");
  }
}

TEST(CellSplit, CellsWithoutASplitAreCountedAndLeftOut) {
  const auto grid =
      pbvr::test::makeGrid({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}},
                           {{VTK_TETRA, {0, 1, 2, 3}}, {VTK_CONVEX_POINT_SET, {0, 1, 2, 3, 4}}});
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
  EXPECT_EQ(mesh.report().ignoredUnsupported3D, 1);
  EXPECT_EQ(mesh.view().tets.cellCount, 1);
}

}  // namespace
