// Mesh views and validation: clear errors naming the first offending item,
// degenerate cells skipped and counted, negative orientation accepted.
#include <gtest/gtest.h>
#include <algorithm>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/scene.hpp"

namespace pbvr {
namespace {

// Two tets sharing a face; the second is negatively oriented.
TetMesh twoTets() {
  TetMesh mesh;
  mesh.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  mesh.tets = {0, 1, 2, 3, 2, 1, 3, 4};
  mesh.fields.push_back({"s", {0.0, 0.25, 0.5, 0.75, 1.0}});
  return mesh;
}

template <typename Error>
std::string messageOf(const TetMesh& mesh, const std::string& field = "s") {
  try {
    validateMesh(mesh.view(), field);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(MeshValidation, AcceptsAValidMeshAndCountsOrientation) {
  const MeshCheck check = validateMesh(twoTets().view(), "s");
  EXPECT_EQ(check.cells, 2);
  EXPECT_EQ(check.degenerateCells, 0);
  EXPECT_EQ(check.negativeCells, 1);
}

TEST(MeshValidation, RejectsAnEmptyMesh) {
  TetMesh mesh;
  EXPECT_NE(messageOf<InvalidMeshError>(mesh, "").find("no points"), std::string::npos);
  mesh = twoTets();
  mesh.tets.clear();
  EXPECT_NE(messageOf<InvalidMeshError>(mesh).find("no cells"), std::string::npos);
}

TEST(MeshValidation, NamesTheFirstIndexOutOfRange) {
  TetMesh mesh = twoTets();
  mesh.tets[6] = 7;
  mesh.tets[7] = -1;
  const std::string message = messageOf<InvalidMeshError>(mesh);
  EXPECT_NE(message.find("tet 1 refers to point 7"), std::string::npos) << message;
  EXPECT_NE(message.find("5 points"), std::string::npos) << message;
}

TEST(MeshValidation, NamesTheFirstNonFiniteCoordinate) {
  TetMesh mesh = twoTets();
  mesh.xyz[7] = std::numeric_limits<double>::quiet_NaN();  // point 2, y
  mesh.xyz[14] = std::numeric_limits<double>::infinity();  // point 4, z
  const std::string message = messageOf<InvalidMeshError>(mesh);
  EXPECT_NE(message.find("point 2 "), std::string::npos) << message;
}

TEST(MeshValidation, RejectsValuesBeyondFloatRange) {
  TetMesh mesh = twoTets();
  mesh.xyz[12] = 1e39;  // point 4, x: finite in double, inf in float
  EXPECT_NE(messageOf<InvalidMeshError>(mesh).find("point 4 "), std::string::npos);
  mesh = twoTets();
  mesh.fields[0].values[1] = -1e300;
  EXPECT_NE(messageOf<InvalidMeshError>(mesh).find("point 1"), std::string::npos);
}

TEST(MeshValidation, ChecksTheField) {
  TetMesh mesh = twoTets();
  mesh.fields[0].values[3] = std::numeric_limits<double>::infinity();
  EXPECT_NE(messageOf<InvalidMeshError>(mesh).find("point 3"), std::string::npos);
  mesh = twoTets();
  mesh.fields[0].values.pop_back();
  EXPECT_NE(messageOf<InvalidMeshError>(mesh).find("4 values, expected 5"), std::string::npos);
  const std::string missing = messageOf<InvalidMeshError>(twoTets(), "temperature");
  EXPECT_NE(missing.find("no field 'temperature'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("fields: s"), std::string::npos) << missing;
}

TEST(MeshValidation, SkipsAndCountsDegenerateCells) {
  TetMesh mesh = twoTets();
  mesh.xyz.insert(mesh.xyz.end(), {0.5, 0.5, 0.0});  // point 5 in the plane z = 0
  mesh.fields[0].values.push_back(0.5);
  mesh.tets.insert(mesh.tets.end(), {0, 1, 2, 5});  // flat: zero volume
  mesh.tets.insert(mesh.tets.end(), {0, 1, 1, 3});  // repeated vertex
  const MeshCheck check = validateMesh(mesh.view(), "s");
  EXPECT_EQ(check.cells, 4);
  EXPECT_EQ(check.degenerateCells, 2);
  const Scene scene(mesh.view(), "s");
  EXPECT_EQ(scene.cellVolume()[2], 0.0);
  EXPECT_EQ(scene.cellVolume()[3], 0.0);
  EXPECT_NEAR(scene.totalVolume(), 1.0 / 6.0 + 1.0 / 3.0, 1e-15);
}

TEST(MeshValidation, AcceptsEveryLayoutAndType) {
  const TetMesh reference = twoTets();
  std::vector<float> x, y, z, s;
  for (int p = 0; p < 5; ++p) {
    x.push_back(static_cast<float>(reference.xyz[3 * p]));
    y.push_back(static_cast<float>(reference.xyz[3 * p + 1]));
    z.push_back(static_cast<float>(reference.xyz[3 * p + 2]));
    s.push_back(static_cast<float>(reference.fields[0].values[p]));
  }
  const std::vector<std::int32_t> tets32(reference.tets.begin(), reference.tets.end());
  TetMeshView view;
  view.points = PointsView::separate(x.data(), y.data(), z.data(), 5);
  view.tets = TetsView::of(tets32.data(), 2);
  view.fields.push_back({"s", ArrayView::of(s.data(), 5)});
  const Scene separate(view, "s");
  const Scene interleaved(reference.view(), "s");
  EXPECT_TRUE(std::ranges::equal(separate.px(), interleaved.px()));
  EXPECT_TRUE(std::ranges::equal(separate.tets(), interleaved.tets()));
  EXPECT_NEAR(separate.totalVolume(), interleaved.totalVolume(), 1e-7);

  // A strided field: every other value of a larger array.
  std::vector<double> strided;
  for (double v : reference.fields[0].values) strided.insert(strided.end(), {v, -99.0});
  view.fields[0].values = ArrayView::of(strided.data(), 5, 2 * sizeof(double));
  EXPECT_TRUE(std::ranges::equal(Scene(view, "s").scalar(), interleaved.scalar()));
}

TEST(MeshValidation, SceneRejectsAllDegenerateMeshes) {
  TetMesh mesh = twoTets();
  mesh.tets = {0, 0, 1, 2};
  EXPECT_THROW(Scene(mesh.view(), "s"), InvalidMeshError);
}

TEST(MeshValidation, SceneUsesTheFirstFieldByDefault) {
  TetMesh mesh = twoTets();
  mesh.fields.push_back({"t", {1, 2, 3, 4, 5}});
  const Scene scene(mesh.view(), "");
  EXPECT_EQ(scene.fieldName(), "s");
  EXPECT_FLOAT_EQ(scene.scalarMax(), 1.0f);
  EXPECT_EQ(Scene(mesh.view(), "t").scalarMin(), 1.0f);
}

}  // namespace
}  // namespace pbvr
