// Fields and points: what is shared with VTK, selectors, cell data both ways,
// composite inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSOADataArrayTemplate.h>

#include "pbvr/error.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"
#include "support/grids.hpp"

namespace {

using pbvr::test::addArray;
using pbvr::vtk::CellDataMode;
using pbvr::vtk::ConvertOptions;

// Two unit cubes side by side along x (12 points), plus a point of no cell.
vtkSmartPointer<vtkUnstructuredGrid> twoCubes(bool doublePoints = false) {
  return pbvr::test::makeGrid(
      {{0, 0, 0},
       {1, 0, 0},
       {1, 1, 0},
       {0, 1, 0},
       {0, 0, 1},
       {1, 0, 1},
       {1, 1, 1},
       {0, 1, 1},
       {2, 0, 0},
       {2, 1, 0},
       {2, 1, 1},
       {2, 0, 1},
       {5, 5, 5}},
      {{VTK_HEXAHEDRON, {0, 1, 2, 3, 4, 5, 6, 7}}, {VTK_HEXAHEDRON, {1, 8, 9, 2, 5, 11, 10, 6}}},
      doublePoints);
}

ConvertOptions select(std::vector<std::string> fields,
                      CellDataMode mode = CellDataMode::AverageToPoints) {
  ConvertOptions options;
  options.fields = std::move(fields);
  options.cellData = mode;
  return options;
}

double value(const pbvr::TetMeshView& view, const std::string& field, std::int64_t point) {
  const pbvr::FieldView* found = view.findField(field);
  EXPECT_NE(found, nullptr) << field;
  return found != nullptr ? found->values.at(point) : NAN;
}

TEST(Points, FloatAndDoublePointsAreSharedWithVtk) {
  for (const bool doublePoints : {false, true}) {
    const auto grid = twoCubes(doublePoints);
    const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
    EXPECT_TRUE(mesh.report().pointsShared);
    EXPECT_EQ(mesh.view().points.x.data, grid->GetPoints()->GetData()->GetVoidPointer(0));
    EXPECT_EQ(mesh.view().points.x.type,
              doublePoints ? pbvr::ValueType::Float64 : pbvr::ValueType::Float32);
    EXPECT_EQ(mesh.view().points.count(), 13);
  }
}

TEST(Points, OtherLayoutsAreCopied) {
  const auto grid = twoCubes();
  // Structure-of-arrays points: x, y and z in three buffers.
  auto soa = vtkSmartPointer<vtkSOADataArrayTemplate<float>>::New();
  soa->SetNumberOfComponents(3);
  soa->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p) soa->SetTuple(p, grid->GetPoint(p));
  grid->GetPoints()->SetData(soa);
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
  EXPECT_FALSE(mesh.report().pointsShared);
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p) {
    EXPECT_EQ(mesh.view().points.x.at(p), grid->GetPoint(p)[0]);
    EXPECT_EQ(mesh.view().points.z.at(p), grid->GetPoint(p)[2]);
  }
}

TEST(Points, TheMeshOutlivesTheCallersReference) {
  pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(twoCubes());  // the grid's last reference
  const pbvr::vtk::VtkTetMesh moved = std::move(mesh);
  EXPECT_EQ(moved.view().points.x.at(8), 2.0);
  EXPECT_NO_THROW(pbvr::validateMesh(moved.view()));
}

TEST(Fields, ScalarAndComponentArraysAreShared) {
  const auto grid = twoCubes();
  vtkFloatArray* t = addArray<vtkFloatArray>(grid, false, "t", 1, [](auto p, int) { return p; });
  vtkFloatArray* v =
      addArray<vtkFloatArray>(grid, false, "v", 3, [](auto p, int c) { return 10 * p + c; });
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid, select({"t", "v:y"}));
  const pbvr::TetMeshView& view = mesh.view();
  EXPECT_EQ(view.findField("t")->values.data, t->GetPointer(0));
  EXPECT_EQ(view.findField("v:y")->values.data, v->GetPointer(1));
  EXPECT_EQ(view.findField("v:y")->values.strideBytes, 3 * static_cast<int>(sizeof(float)));
  EXPECT_EQ(value(view, "v:y", 4), 41.0);
  EXPECT_EQ(mesh.report().sharedFields, (std::vector<std::string>{"t", "v:y"}));
}

TEST(Fields, VectorSelectors) {
  const auto grid = twoCubes();
  addArray<vtkDoubleArray>(grid, false, "V", 3,
                           [](auto p, int c) { return c == 0 ? 3.0 * p : 4.0 * p * (c == 1); });
  const pbvr::vtk::VtkTetMesh mesh =
      pbvr::vtk::fromVtk(grid, select({"V", "V:magnitude", "V:0", "V:x", "V:1", "V:z", "V:2"}));
  const pbvr::TetMeshView& view = mesh.view();
  for (std::int64_t p = 0; p < 13; ++p) {
    EXPECT_DOUBLE_EQ(value(view, "V", p), 5.0 * p);  // a vector array alone: its magnitude
    EXPECT_DOUBLE_EQ(value(view, "V:magnitude", p), 5.0 * p);
    EXPECT_EQ(value(view, "V:0", p), 3.0 * p);
    EXPECT_EQ(value(view, "V:x", p), 3.0 * p);
    EXPECT_EQ(value(view, "V:1", p), 4.0 * p);
    EXPECT_EQ(value(view, "V:z", p), 0.0);
  }
  EXPECT_EQ(view.fields.size(), 7u);
}

TEST(Fields, IntegerArraysBecomeDoubles) {
  const auto grid = twoCubes();
  addArray<vtkIntArray>(grid, false, "id", 1, [](auto p, int) { return 1000 + p; });
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid, select({"id"}));
  EXPECT_EQ(mesh.view().findField("id")->values.type, pbvr::ValueType::Float64);
  EXPECT_EQ(value(mesh.view(), "id", 12), 1012.0);
  EXPECT_TRUE(mesh.report().sharedFields.empty());
}

TEST(Fields, AMissingArrayOrComponentListsTheArrays) {
  const auto grid = twoCubes();
  addArray<vtkFloatArray>(grid, false, "V", 3, [](auto, int) { return 1.0; });
  addArray<vtkFloatArray>(grid, true, "pressure", 1, [](auto, int) { return 1.0; });
  for (const char* selector : {"W", "V:3", "V:w", "V:-1", "pressure:1"}) {
    try {
      pbvr::vtk::fromVtk(grid, select({selector}));
      ADD_FAILURE() << selector << ": no error";
    } catch (const pbvr::vtk::UnknownFieldError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(selector), std::string::npos) << message;
      if (std::string(selector) == "W") {
        EXPECT_EQ(message, "no array 'W' (point arrays: V (3 components); cell arrays: pressure)");
      }
    }
  }
}

TEST(Fields, EveryArrayByDefaultNoneOnRequest) {
  const auto grid = twoCubes();
  addArray<vtkFloatArray>(grid, false, "a", 1, [](auto, int) { return 1.0; });
  addArray<vtkFloatArray>(grid, false, "V", 3, [](auto, int) { return 1.0; });
  addArray<vtkFloatArray>(grid, true, "c", 1, [](auto, int) { return 1.0; });
  addArray<vtkFloatArray>(grid, true, "a", 1,
                          [](auto, int) { return 1.0; });  // hidden by point "a"
  const pbvr::vtk::VtkTetMesh all = pbvr::vtk::fromVtk(grid);
  ASSERT_EQ(all.view().fields.size(), 3u);
  EXPECT_EQ(all.view().fields[0].name, "a");
  EXPECT_EQ(all.view().fields[1].name, "V");
  EXPECT_EQ(all.view().fields[2].name, "c");
  EXPECT_TRUE(pbvr::vtk::fromVtk(grid, select({})).view().fields.empty());
}

TEST(CellData, AveragedToPointsByDefault) {
  const auto grid = twoCubes();
  addArray<vtkFloatArray>(grid, true, "c", 1, [](auto cell, int) { return cell == 0 ? 1.0 : 3.0; });
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid, select({"c"}));
  const pbvr::TetMeshView& view = mesh.view();
  EXPECT_EQ(view.points.count(), 13);
  EXPECT_FALSE(mesh.report().pointsPerTet);
  EXPECT_EQ(value(view, "c", 0), 1.0);   // first cube only
  EXPECT_EQ(value(view, "c", 1), 2.0);   // the shared face: the mean
  EXPECT_EQ(value(view, "c", 8), 3.0);   // second cube only
  EXPECT_EQ(value(view, "c", 12), 1.0);  // no 3D cell: the smallest mean
}

TEST(CellData, ConstantPerCellGivesEachTetItsOwnPoints) {
  const auto grid = twoCubes();
  addArray<vtkFloatArray>(grid, true, "c", 1, [](auto cell, int) { return cell == 0 ? 1.0 : 3.0; });
  addArray<vtkFloatArray>(grid, false, "x", 1, [&](auto p, int) { return grid->GetPoint(p)[0]; });
  const pbvr::vtk::VtkTetMesh mesh =
      pbvr::vtk::fromVtk(grid, select({"c", "x"}, CellDataMode::PerCellConstant));
  const pbvr::TetMeshView& view = mesh.view();
  ASSERT_EQ(view.tets.cellCount, 12);
  EXPECT_EQ(view.points.count(), 4 * 12);
  EXPECT_TRUE(mesh.report().pointsPerTet);
  for (std::int64_t t = 0; t < 12; ++t) {
    const double cellValue = mesh.sourceCells()[t] == 0 ? 1.0 : 3.0;
    for (int corner = 0; corner < 4; ++corner) {
      const std::int64_t point = view.tets.index(t, corner);
      EXPECT_EQ(point, 4 * t + corner);
      EXPECT_EQ(value(view, "c", point), cellValue);
      // Point arrays follow their points.
      EXPECT_EQ(value(view, "x", point), view.points.x.at(point));
    }
  }
  EXPECT_EQ(pbvr::validateMesh(view).degenerateCells, 0);
}

TEST(CellData, ConstantModeWithoutCellArraysKeepsThePoints) {
  const auto grid = twoCubes();
  addArray<vtkFloatArray>(grid, false, "t", 1, [](auto p, int) { return p; });
  const pbvr::vtk::VtkTetMesh mesh =
      pbvr::vtk::fromVtk(grid, select({"t"}, CellDataMode::PerCellConstant));
  EXPECT_FALSE(mesh.report().pointsPerTet);
  EXPECT_TRUE(mesh.report().pointsShared);
}

// Block 0: a cube; block 1: a tet; block 2: a triangle only (skipped).
template <typename Composite>
vtkSmartPointer<Composite> threeBlocks(bool fieldEverywhere) {
  auto cube = pbvr::test::makeGrid(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{VTK_HEXAHEDRON, {0, 1, 2, 3, 4, 5, 6, 7}}});
  auto tet = pbvr::test::makeGrid({{2, 0, 0}, {3, 0, 0}, {2, 1, 0}, {2, 0, 1}},
                                  {{VTK_TETRA, {0, 1, 2, 3}}}, true);
  auto triangle =
      pbvr::test::makeGrid({{0, 0, 5}, {1, 0, 5}, {0, 1, 5}}, {{VTK_TRIANGLE, {0, 1, 2}}});
  addArray<vtkFloatArray>(cube, false, "t", 1, [](auto p, int) { return p; });
  if (fieldEverywhere)
    addArray<vtkDoubleArray>(tet, false, "t", 1, [](auto p, int) { return 100 + p; });
  auto composite = vtkSmartPointer<Composite>::New();
  if constexpr (std::is_same_v<Composite, vtkPartitionedDataSetCollection>) {
    auto first = vtkSmartPointer<vtkPartitionedDataSet>::New();
    first->SetPartition(0, cube);
    first->SetPartition(1, tet);
    auto second = vtkSmartPointer<vtkPartitionedDataSet>::New();
    second->SetPartition(0, triangle);
    composite->SetPartitionedDataSet(0, first);
    composite->SetPartitionedDataSet(1, second);
  } else if constexpr (std::is_same_v<Composite, vtkPartitionedDataSet>) {
    composite->SetPartition(0, cube);
    composite->SetPartition(1, tet);
    composite->SetPartition(2, triangle);
  } else {
    composite->SetBlock(0, cube);
    composite->SetBlock(1, tet);
    composite->SetBlock(2, triangle);
  }
  return composite;
}

template <typename Composite>
void expectMerged() {
  const pbvr::vtk::VtkTetMesh mesh =
      pbvr::vtk::fromVtk(threeBlocks<Composite>(true), select({"t"}));
  const pbvr::TetMeshView& view = mesh.view();
  EXPECT_EQ(mesh.report().blocks, 2);
  EXPECT_EQ(mesh.report().ignored2D, 1);
  EXPECT_FALSE(mesh.report().pointsShared);
  ASSERT_EQ(view.points.count(), 8 + 4);
  ASSERT_EQ(view.tets.cellCount, 6 + 1);
  // Points concatenated: the tet's points follow the cube's.
  EXPECT_EQ(view.points.x.at(9), 3.0);
  EXPECT_EQ(value(view, "t", 7), 7.0);
  EXPECT_EQ(value(view, "t", 9), 101.0);
  for (int corner = 0; corner < 4; ++corner) EXPECT_GE(view.tets.index(6, corner), 8);
  EXPECT_EQ(mesh.sourceCells().back(), 1);  // block 1's cell 0 follows block 0's cell
  EXPECT_THROW(pbvr::vtk::fromVtk(threeBlocks<Composite>(false), select({"t"})),
               pbvr::vtk::UnknownFieldError);
}

TEST(Composite, MultiBlockIsMerged) {
  expectMerged<vtkMultiBlockDataSet>();
}
TEST(Composite, PartitionedDataSetIsMerged) {
  expectMerged<vtkPartitionedDataSet>();
}
TEST(Composite, PartitionedDataSetCollectionIsMerged) {
  expectMerged<vtkPartitionedDataSetCollection>();
}

TEST(Composite, OtherDataIsAnError) {
  EXPECT_THROW(pbvr::vtk::fromVtk(nullptr), pbvr::InvalidArgumentError);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  EXPECT_THROW(pbvr::vtk::fromVtk(poly), pbvr::InvalidArgumentError);
  auto blocks = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  blocks->SetBlock(0, poly);
  EXPECT_THROW(pbvr::vtk::fromVtk(blocks), pbvr::InvalidArgumentError);
}

TEST(Conversion, ToTetMeshCopiesTheView) {
  const auto grid = twoCubes();
  addArray<vtkFloatArray>(grid, false, "V", 3, [](auto p, int c) { return p + c; });
  const pbvr::vtk::VtkTetMesh mesh = pbvr::vtk::fromVtk(grid);
  const pbvr::TetMesh copy = mesh.toTetMesh();
  ASSERT_EQ(copy.pointCount(), 13);
  ASSERT_EQ(copy.cellCount(), 12);
  for (std::int64_t p = 0; p < 13; ++p) {
    EXPECT_EQ(copy.xyz[3 * p + 1], mesh.view().points.y.at(p));
    EXPECT_EQ(copy.fields.at(0).values[p], mesh.view().fields.at(0).values.at(p));
  }
  for (std::int64_t t = 0; t < 12; ++t)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(copy.tets[4 * t + k], mesh.view().tets.index(t, k));
}

}  // namespace
