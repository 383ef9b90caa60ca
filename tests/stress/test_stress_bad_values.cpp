// NaN and Inf in scalars and in points (issue 21): a Scene refuses them with
// an InvalidMeshError naming the point, a field update refuses them and
// leaves the scene as it was; and where they reach the renderer anyway (a
// solver writing into arrays a Scene borrows, against its contract), no pixel
// is NaN: a NaN scalar takes the TF's first entry, a point that is not finite
// projects nowhere.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A solver's packed float32 and int32 arrays, which a Scene borrows in place.
struct SolverArrays {
  std::vector<float> x, y, z, field;
  std::vector<std::int32_t> tets;
  explicit SolverArrays(const TetMesh& mesh) : tets(mesh.tets.begin(), mesh.tets.end()) {
    for (std::int64_t p = 0; p < mesh.pointCount(); ++p) {
      x.push_back(static_cast<float>(mesh.xyz[3 * p]));
      y.push_back(static_cast<float>(mesh.xyz[3 * p + 1]));
      z.push_back(static_cast<float>(mesh.xyz[3 * p + 2]));
      field.push_back(static_cast<float>(mesh.fields[0].values[p]));
    }
  }
  std::int64_t points() const { return static_cast<std::int64_t>(x.size()); }
  TetMeshView view() const {
    return {PointsView::separate(x.data(), y.data(), z.data(), points()),
            TetsView::of(tets.data(), static_cast<std::int64_t>(tets.size() / 4)),
            {FieldView{"x", ArrayView::of(field.data(), points())}}};
  }
};

// The message of the InvalidMeshError that building a Scene of `arrays`
// throws; a test failure (and "") for anything else.
std::string sceneError(const SolverArrays& arrays) {
  try {
    const Scene scene(arrays.view(), "x", SceneArrays::Borrow);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidMeshError& error) {
    return error.what();
  }
  return "";
}

TEST(StressBadValues, ASceneRefusesNaNAndInfNamingThePoint) {
  const TetMesh mesh = test::xRampBox(3);
  for (const float bad : {kNaN, kInf, -kInf}) {
    SCOPED_TRACE(bad);
    SolverArrays arrays(mesh);
    arrays.field[17] = bad;
    EXPECT_NE(sceneError(arrays).find("not finite in float at point 17"), std::string::npos);
    arrays = SolverArrays(mesh);
    arrays.y[23] = bad;
    EXPECT_NE(sceneError(arrays).find("point 23 has a coordinate that is not finite"),
              std::string::npos);
  }
}

TEST(StressBadValues, AFieldUpdateWithNaNIsRefusedAndTheSceneStays) {
  const SolverArrays arrays(test::xRampBox(3));
  const Scene scene(arrays.view(), "x", SceneArrays::Borrow);
  std::vector<float> update = arrays.field;
  update[5] = kNaN;
  EXPECT_THROW(Scene(scene, FieldView{"x", ArrayView::of(update.data(), arrays.points())}),
               InvalidMeshError);
  EXPECT_EQ(scene.scalarMin(), -1.0f);
  EXPECT_EQ(scene.scalarMax(), 1.0f);
}

using StressBadValues = test::BackendTest;

// NaN or Inf written into borrowed arrays after validation: every cell that
// touches such a point gets NaN or infinite scalars (a NaN takes the TF's
// first entry, an infinity an end entry) or positions (dropped by the
// projection). The frame renders in every mode and no pixel is bad.
TEST_P(StressBadValues, ValuesBrokenAfterValidationGiveNoBadPixel) {
  SolverArrays arrays(test::xRampBox(4));
  const Scene scene(arrays.view(), "x", SceneArrays::Borrow);
  ASSERT_EQ(scene.px().data(), arrays.x.data());  // read in place
  for (std::int64_t p = 0; p < arrays.points(); p += 7) {
    arrays.field[p] = p % 3 == 0 ? kNaN : (p % 3 == 1 ? kInf : -kInf);
    if (p % 2 == 0) arrays.z[p] = p % 4 == 0 ? kNaN : kInf;
  }
  // Opaque at both ends, so that NaN and infinite scalars emit.
  TransferFunction tf(
      std::vector<Rgba>{
          {1.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f, 0.2f}, {0.0f, 0.0f, 1.0f, 1.0f}},
      -1.0f, 1.0f);
  for (const DensityModel density : {DensityModel::Paper, DensityModel::OpacityCorrect})
    for (const Classification classification :
         {Classification::Post, Classification::Pre, Classification::Pixel}) {
      SCOPED_TRACE(testing::Message()
                   << static_cast<int>(density) << " " << static_cast<int>(classification));
      RenderSettings settings;
      settings.width = settings.height = 32;
      settings.particleBudget = 100'000;
      settings.density = density;
      settings.unitDistance = 0.5;
      settings.classification = classification;
      settings.depthEnhancement = true;
      settings.gaussian = true;
      const Frame frame = test::renderFramed(GetParam(), scene, tf, settings);
      EXPECT_EQ(test::firstBadPixel(frame.image), -1);
      EXPECT_GT(test::coverage(frame.image), 0.05);
      // Paper mode projects the kept candidates: the broken positions among
      // them are dropped (opacity-correct mode projects first, and counts
      // only what it projected as emitted).
      if (density == DensityModel::Paper)
        EXPECT_LT(frame.stats.particlesProjected, frame.stats.particlesEmitted);
    }
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressBadValues);

}  // namespace
}  // namespace pbvr
