// rfa::writeMesh / readMesh: the .pbvm file a mesh travels in.
#include <gtest/gtest.h>

#include <filesystem>

#include "pbvr/io.hpp"
#include "rfa/mesh.hpp"
#include "support/structured_box.hpp"

namespace rfa {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rfa_test_" + name)).string();
}

TEST(MeshIo, RoundTripKeepsPointsTetsAndTagsExactly) {
  Mesh mesh = test::structuredBox(3, 0.08);
  mesh.points[5] = 1.0 / 3.0;  // a coordinate no short decimal writes exactly
  mesh.pointTags[7] = kElectrode | kShaft;
  mesh.pointTags[20] = kVessel | kOuter;
  const std::string path = tempPath("round_trip.pbvm");
  writeMesh(path, mesh);
  const Mesh back = readMesh(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.points, mesh.points);
  EXPECT_EQ(back.tets, mesh.tets);
  EXPECT_EQ(back.pointTags, mesh.pointTags);
}

TEST(MeshIo, AMeshWithoutTagsOrWithBadTagsIsRefused) {
  const Mesh mesh = test::structuredBox(1, 1.0);
  pbvr::TetMesh plain;
  plain.xyz = mesh.points;
  plain.tets.assign(mesh.tets.begin(), mesh.tets.end());
  plain.fields.push_back({"temperature", std::vector<double>(mesh.pointCount(), 1.0)});
  const std::string path = tempPath("untagged.pbvm");
  pbvr::writePbvrMesh(path, plain);
  try {
    readMesh(path);
    ADD_FAILURE() << "no error for a mesh without a boundary field";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("boundary"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  plain.fields[0] = {"boundary", std::vector<double>(mesh.pointCount(), 16.0)};
  pbvr::writePbvrMesh(path, plain);
  EXPECT_THROW(readMesh(path), std::runtime_error);
  plain.fields[0] = {"boundary", std::vector<double>(mesh.pointCount(), 2.5)};
  pbvr::writePbvrMesh(path, plain);
  EXPECT_THROW(readMesh(path), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rfa
