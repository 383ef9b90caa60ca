// Files: VTK's readers behind one FileError, .pvtu, Exodus, and writeVtu.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/io.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"
#include "support/allocation_limit.hpp"
#include "support/test_data.hpp"

namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed at the end.
class VtkFiles : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           (std::string("pbvr-test-vtk-") +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  }

  // The first `bytes` bytes of a data file, under `name`.
  std::string truncatedCopy(const std::string& source, std::size_t bytes,
                            const std::string& name) const {
    std::ifstream in(pbvr::test::dataFile(source), std::ios::binary);
    std::string content(std::istreambuf_iterator<char>(in), {});
    return write(name, content.substr(0, bytes));
  }

  // The FileError message of reading `file`; fails the test unless there is
  // one and VTK printed nothing.
  static std::string readError(const std::string& file) {
    testing::internal::CaptureStderr();
    std::string message;
    try {
      pbvr::vtk::readMesh(file);
      ADD_FAILURE() << "no error for " << file;
    } catch (const pbvr::FileError& error) {
      message = error.what();
    }
    const std::string printed = testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "") << "VTK wrote to stderr";
    EXPECT_NE(message.find(file), std::string::npos) << message;
    return message;
  }

  fs::path dir_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(VtkFiles, MissingFile) {
  EXPECT_TRUE(contains(readError(path("none.vtu")), "no such file"));
}

TEST_F(VtkFiles, TextThatIsNotVtkXml) {
  const std::string file = write("garbage.vtu", "this is not a VTK file\n");
  EXPECT_TRUE(contains(readError(file), "not a VTK XML UnstructuredGrid"));
}

TEST_F(VtkFiles, LegacyFileWithTheXmlSuffix) {
  std::ifstream in(pbvr::test::dataFile("uGridEx.vtk"));
  const std::string file = write("legacy.vtu", std::string(std::istreambuf_iterator<char>(in), {}));
  EXPECT_TRUE(contains(readError(file), "not a VTK XML UnstructuredGrid"));
}

TEST_F(VtkFiles, TruncatedBluntFin) {
  const std::size_t size = fs::file_size(pbvr::test::dataFile("bluntfin.vtu"));
  // In the XML header, in the appended data, and just before the closing tags.
  for (const std::size_t bytes : {std::size_t{1'000}, size / 2, size - 20}) {
    const std::string file = truncatedCopy("bluntfin.vtu", bytes, "bluntfin.vtu");
    readError(file);
  }
}

TEST_F(VtkFiles, TruncatedLegacyFile) {
  const std::size_t size = fs::file_size(pbvr::test::dataFile("post8750.vtk"));
  for (const std::size_t bytes : {size / 2, size * 99 / 100})
    readError(truncatedCopy("post8750.vtk", bytes, "post.vtk"));
}

TEST_F(VtkFiles, TruncatedExodusFile) {
  const std::size_t size = fs::file_size(pbvr::test::dataFile("disk_out_ref.ex2"));
  EXPECT_TRUE(contains(readError(truncatedCopy("disk_out_ref.ex2", 1'000, "disk.ex2")),
                       "header ends early"));
  // NetCDF itself would fill the missing data with zeros.
  EXPECT_TRUE(contains(readError(truncatedCopy("disk_out_ref.ex2", size * 9 / 10, "disk.ex2")),
                       "truncated"));
}

TEST_F(VtkFiles, NotExodus) {
  const std::string file = write("garbage.e", "not NetCDF\n");
  EXPECT_TRUE(contains(readError(file), "not an Exodus II file"));
}

TEST_F(VtkFiles, LegacyPolyData) {
  const std::string file =
      write("surface.vtk",
            "# vtk DataFile Version 3.0\ns\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
            "0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 2\n");
  EXPECT_TRUE(contains(readError(file), "vtkPolyData"));
}

TEST_F(VtkFiles, UnknownSuffix) {
  const std::string file = write("mesh.stl", "solid\n");
  EXPECT_TRUE(contains(readError(file), "unknown suffix"));
  EXPECT_FALSE(pbvr::vtk::isVtkFile(file));
  EXPECT_TRUE(pbvr::vtk::isVtkFile("A.VTU"));
  EXPECT_TRUE(pbvr::vtk::isVtkFile("run.e"));
}

TEST_F(VtkFiles, TwoDimensionalGrid) {
  const std::string file =
      write("surface.vtk",
            "# vtk DataFile Version 3.0\ns\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
            "0 0 0 1 0 0 0 1 0 1 1 0\nCELLS 2 9\n3 0 1 2\n4 0 1 3 2\nCELL_TYPES 2\n5\n9\n");
  try {
    pbvr::vtk::readMesh(file);
    FAIL() << "no error";
  } catch (const pbvr::InvalidMeshError& error) {
    EXPECT_EQ(std::string(error.what()),
              file + ": the grid has no 3D cells (2 2D, 0 1D, 0 0D cells ignored)");
  }
}

TEST_F(VtkFiles, MissingArrayNamesTheFileAndTheArrays) {
  pbvr::vtk::ConvertOptions options;
  options.fields = std::vector<std::string>{"Pressure"};
  const std::string file = pbvr::test::dataFile("bluntfin.vtu");
  try {
    pbvr::vtk::readMesh(file, options);
    FAIL() << "no error";
  } catch (const pbvr::vtk::UnknownFieldError& error) {
    EXPECT_EQ(std::string(error.what()),
              file + ": no array 'Pressure' (point arrays: Density; cell arrays: none)");
  }
}

TEST_F(VtkFiles, ExodusArraysAreTheSimulationsFields) {
  const auto data = pbvr::vtk::readDataObject(pbvr::test::dataFile("disk_out_ref.ex2"));
  std::vector<std::string> names;
  for (const pbvr::vtk::ArrayInfo& array : pbvr::vtk::listArrays(data)) names.push_back(array.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Temp", "V", "Pres", "AsH3", "GaMe3", "CH4", "H2"}));
}

TEST_F(VtkFiles, ListArraysGivesComponentsAndRanges) {
  const auto data = pbvr::vtk::readDataObject(pbvr::test::dataFile("can.vtu"));
  const std::vector<pbvr::vtk::ArrayInfo> arrays = pbvr::vtk::listArrays(data);
  ASSERT_EQ(arrays.size(), 6u);
  EXPECT_EQ(arrays[0].name, "DISPL");
  EXPECT_EQ(arrays[0].components, 3);
  EXPECT_EQ(arrays[0].ranges.size(), 4u);  // x, y, z, magnitude
  EXPECT_LT(arrays[0].ranges[3].first, arrays[0].ranges[3].second);
  EXPECT_EQ(arrays[5].name, "EQPS");
  EXPECT_TRUE(arrays[5].cellData);
}

TEST_F(VtkFiles, WriteThenReadIsExact) {
  pbvr::TetMesh mesh;
  mesh.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1.0 / 3.0, 1.0 / 7.0, 1e-300};
  mesh.tets = {0, 1, 2, 3, 1, 2, 3, 4};
  mesh.fields = {{"temperature", {300, 310.5, 320, 330.25, 1.0 / 3.0}},
                 {"pressure:x", {-1, 0, 1, 2, 3}}};
  const std::string file = path("mesh.vtu");
  pbvr::vtk::writeVtu(file, mesh);
  const pbvr::TetMesh back = pbvr::vtk::readMesh(file);
  EXPECT_EQ(back.xyz, mesh.xyz);
  EXPECT_EQ(back.tets, mesh.tets);
  ASSERT_EQ(back.fields.size(), 2u);
  EXPECT_EQ(back.fields[0].name, "temperature");
  EXPECT_EQ(back.fields[0].values, mesh.fields[0].values);
  EXPECT_EQ(back.fields[1].name, "pressure:x");
  EXPECT_EQ(back.fields[1].values, mesh.fields[1].values);
}

TEST_F(VtkFiles, FloatViewsAreWrittenAsFloat) {
  const float xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const float values[] = {1, 2, 3, 4};
  const std::int32_t tets[] = {0, 1, 2, 3};
  pbvr::TetMeshView view;
  view.points = pbvr::PointsView::interleaved(xyz, 4);
  view.tets = pbvr::TetsView::of(tets, 1);
  view.fields.push_back({"f", pbvr::ArrayView::of(values, 4)});
  pbvr::vtk::writeVtu(path("float.vtu"), view);
  const pbvr::vtk::VtkTetMesh back = pbvr::vtk::readVtkTetMesh(path("float.vtu"));
  EXPECT_EQ(back.view().points.x.type, pbvr::ValueType::Float32);
  EXPECT_EQ(back.view().fields.at(0).values.type, pbvr::ValueType::Float32);
  EXPECT_EQ(back.view().fields.at(0).values.at(3), 4.0);
}

TEST_F(VtkFiles, WritingABadMeshCreatesNoFile) {
  pbvr::TetMesh mesh;
  mesh.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  mesh.tets = {0, 1, 2, 9};
  EXPECT_THROW(pbvr::vtk::writeVtu(path("bad.vtu"), mesh), pbvr::InvalidMeshError);
  EXPECT_FALSE(fs::exists(path("bad.vtu")));
  mesh.tets = {0, 1, 2, 3};
  mesh.fields = {{"short", {1, 2}}};
  EXPECT_THROW(pbvr::vtk::writeVtu(path("bad.vtu"), mesh), pbvr::InvalidMeshError);
  EXPECT_FALSE(fs::exists(path("bad.vtu")));
}

TEST_F(VtkFiles, WritingIntoAMissingFolderIsAFileError) {
  pbvr::TetMesh mesh;
  mesh.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  mesh.tets = {0, 1, 2, 3};
  testing::internal::CaptureStderr();
  EXPECT_THROW(pbvr::vtk::writeVtu(path("no/such/folder/mesh.vtu"), mesh), pbvr::FileError);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

// A .pvtu of two pieces, written as ParaView writes them.
TEST_F(VtkFiles, ParallelXmlAppendsItsPieces) {
  pbvr::TetMesh first, second;
  first.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  first.tets = {0, 1, 2, 3};
  first.fields = {{"f", {1, 2, 3, 4}}};
  second.xyz = {2, 0, 0, 3, 0, 0, 2, 1, 0, 2, 0, 1};
  second.tets = {0, 1, 2, 3};
  second.fields = {{"f", {5, 6, 7, 8}}};
  pbvr::vtk::writeVtu(path("piece0.vtu"), first);
  pbvr::vtk::writeVtu(path("piece1.vtu"), second);
  const std::string file = write("mesh.pvtu", R"(<?xml version="1.0"?>
<VTKFile type="PUnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <PUnstructuredGrid GhostLevel="0">
    <PPointData>
      <PDataArray type="Float64" Name="f"/>
    </PPointData>
    <PPoints>
      <PDataArray type="Float64" Name="Points" NumberOfComponents="3"/>
    </PPoints>
    <Piece Source="piece0.vtu"/>
    <Piece Source="piece1.vtu"/>
  </PUnstructuredGrid>
</VTKFile>
)");
  const pbvr::TetMesh mesh = pbvr::vtk::readMesh(file);
  EXPECT_EQ(mesh.pointCount(), 8);
  EXPECT_EQ(mesh.cellCount(), 2);
  ASSERT_EQ(mesh.fields.size(), 1u);
  EXPECT_EQ(mesh.fields[0].values, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST_F(VtkFiles, ParallelXmlWithAMissingPieceIsAFileError) {
  const std::string file = write("mesh.pvtu", R"(<?xml version="1.0"?>
<VTKFile type="PUnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <PUnstructuredGrid GhostLevel="0">
    <PPoints>
      <PDataArray type="Float64" Name="Points" NumberOfComponents="3"/>
    </PPoints>
    <Piece Source="missing.vtu"/>
  </PUnstructuredGrid>
</VTKFile>
)");
  testing::internal::CaptureStderr();
  EXPECT_THROW(pbvr::vtk::readMesh(file), pbvr::FileError);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

// Host allocations that fail (forced by AllocationLimit, below the 20 to
// 96 KiB arrays of a 6000-tet box) leave the adapter as OutOfMemoryError.
template <typename Work>
std::string outOfMemoryMessage(Work&& work) {
  try {
    const pbvr::test::AllocationLimit limit(16 << 10);
    work();
  } catch (const pbvr::OutOfMemoryError& error) {
    return error.what();
  } catch (const std::exception& error) {
    ADD_FAILURE() << "not an OutOfMemoryError: " << error.what();
    return "";
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST_F(VtkFiles, AFailedHostAllocationIsAnOutOfMemoryError) {
  const pbvr::TetMesh box = pbvr::makeGradedBoxMesh({.cubesPerAxis = 10});
  const std::string file = path("box.vtu");
  const std::string outOfMemory = " could not be allocated (out of host memory)";
  // (writeVtu is not forced here: its arrays are VTK's, from malloc.)
  pbvr::vtk::writeVtu(file, box);
  const vtkSmartPointer<vtkDataObject> data = pbvr::vtk::readDataObject(file);
  EXPECT_EQ(outOfMemoryMessage([&] { pbvr::vtk::fromVtk(data); }),
            "the tet mesh converted from VTK data" + outOfMemory);
  const pbvr::vtk::VtkTetMesh converted = pbvr::vtk::fromVtk(data);
  EXPECT_EQ(outOfMemoryMessage([&] { converted.toTetMesh(); }),
            "the double-precision copy of the mesh (1331 points, 6000 tets)" + outOfMemory);
  const std::string message = outOfMemoryMessage([&] { pbvr::vtk::readMesh(file); });
  EXPECT_NE(message.find(file), std::string::npos) << message;
}

}  // namespace
