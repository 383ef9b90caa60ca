// The camera inside the volume and particles at the near plane (issue 21):
// what is nearer than the near plane is dropped, what is at it or beyond is
// drawn, and no pixel is NaN even with the eye inside a cell.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/projection.hpp"
#include "frame_plan.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

// Red at scalar 0, blue at 1, opaque.
TransferFunction redToBlue() {
  return TransferFunction(std::vector<Rgba>{{1.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f, 1.0f}},
                          0.0f, 1.0f);
}

using StressCamera = test::BackendTest;

// The eye inside the box, off every vertex, looking along -z: near and far
// from fitDepthRange (near = 1e-4 of far). Paper mode, an opaque TF, l = 1:
// each pixel's frustum holds about 50 particles, so every pixel is hit.
TEST_P(StressCamera, AnEyeInsideTheVolumeSeesVolumeEverywhere) {
  const TetMesh mesh = test::xRampBox(4);
  const Scene scene(mesh.view(), "x");
  Camera camera;
  camera.eye = {0.1, 0.05, 0.02};
  camera.target = {0.1, 0.05, -1.0};
  camera.fitDepthRange(scene.bounds());
  ASSERT_LT(camera.nearPlane, 1e-3);
  RenderSettings settings;
  settings.width = settings.height = 16;
  settings.subpixelLevel = 1;
  settings.particleBudget = 1'000'000;
  Renderer renderer(GetParam());
  const Frame frame = renderer.render(scene, redToBlue(), camera, settings);
  EXPECT_EQ(test::firstBadPixel(frame.image), -1);
  for (const Rgba& p : frame.image.pixels) ASSERT_EQ(p.a, 1.0f);
  // The cells behind the eye are culled, those around it drawn.
  EXPECT_GT(frame.stats.particlesCulled, 0u);
  EXPECT_GT(frame.stats.particlesProjected, 0u);
}

// The same eye in opacity-correct mode. A cell's density bound is taken at
// its nearest depth, the near plane for the cells around the eye, where the
// density grows as 1 / z^2: with near = 1.8e-4 they ask for 5e10 candidates
// (1e8 times what they keep), the budget scales every cell's mean by 2e-5
// and the image is starved. What is asserted is what the frame says: the
// budget bound (densityScale < 1e-3) and no bad pixel. A near plane 1/10 of
// the distance to the box's walls brings the request under the budget and
// the image is covered, as in paper mode.
TEST_P(StressCamera, AnEyeInsideTheVolumeInOpacityModeSaysTheBudgetBinds) {
  const TetMesh mesh = test::xRampBox(4);
  const Scene scene(mesh.view(), "x");
  Camera camera;
  camera.eye = {0.1, 0.05, 0.02};
  camera.target = {0.1, 0.05, -1.0};
  camera.fitDepthRange(scene.bounds());
  RenderSettings settings;
  settings.width = settings.height = 16;
  settings.subpixelLevel = 1;
  settings.particleBudget = 1'000'000;
  settings.density = DensityModel::OpacityCorrect;
  settings.unitDistance = 0.5;
  Renderer renderer(GetParam());
  const Frame starved = renderer.render(scene, redToBlue(), camera, settings);
  EXPECT_EQ(test::firstBadPixel(starved.image), -1);
  EXPECT_TRUE(starved.stats.budgetCapped());
  EXPECT_LT(starved.stats.densityScale, 1e-3);
  camera.nearPlane = 0.1;
  const Frame covered = renderer.render(scene, redToBlue(), camera, settings);
  EXPECT_FALSE(covered.stats.budgetCapped());
  EXPECT_EQ(test::coverage(covered.image), 1.0);
}

// Two tets on the z axis seen from z = 5: the front one (scalar 1, blue) at
// depths [3, 4], the back one (scalar 0, red) at [6, 7]. A near plane at 4
// drops the front one, except particles exactly on the plane (of probability
// 0), and the image is the back one's red; at 2.9 the front one is drawn.
TEST_P(StressCamera, TheNearPlaneDropsWhatIsInFrontOfIt) {
  const TetMesh mesh = test::frontAndBackTets();
  const Scene scene(mesh.view(), "s");
  Camera camera;
  camera.eye = {0.0, 0.0, 5.0};
  camera.farPlane = 10.0;
  RenderSettings settings;
  settings.width = settings.height = 24;
  settings.subpixelLevel = 1;
  settings.particleBudget = 100'000;
  Renderer renderer(GetParam());
  for (const double nearPlane : {4.0, 2.9}) {
    SCOPED_TRACE(nearPlane);
    camera.nearPlane = nearPlane;
    const Image image = renderer.render(scene, redToBlue(), camera, settings).image;
    EXPECT_EQ(test::firstBadPixel(image), -1);
    EXPECT_GT(test::coverage(image), 0.1);
    float blue = 0.0f;
    for (const Rgba& p : image.pixels) blue = std::max(blue, p.b);
    if (nearPlane == 4.0)
      EXPECT_EQ(blue, 0.0f);
    else
      EXPECT_EQ(blue, 1.0f);
  }
}

// The projection itself: a point exactly at the near plane is in view, the
// float just nearer is not; a point at the eye, with a near plane that is 0
// in float (1e-300), is dropped, not projected through a division by zero.
TEST(StressCamera, AParticleAtTheNearPlaneIsDrawnOneNearerIsNot) {
  Camera camera;
  camera.eye = {0.0, 0.0, 0.0};
  camera.target = {0.0, 0.0, -1.0};
  camera.nearPlane = 0.25;
  const detail::ProjectionView view = detail::makeProjection(camera, 64, 64);
  const float nearPlane = view.nearPlane;
  EXPECT_TRUE(detail::projectPoint(view, 0.0f, 0.0f, -nearPlane).inView);
  EXPECT_FALSE(detail::projectPoint(view, 0.0f, 0.0f, -std::nextafter(nearPlane, 0.0f)).inView);
  EXPECT_EQ(detail::projectPoint(view, 0.0f, 0.0f, -nearPlane).depth, nearPlane);

  camera.nearPlane = 1e-300;
  const detail::ProjectionView zeroNear = detail::makeProjection(camera, 64, 64);
  ASSERT_EQ(zeroNear.nearPlane, 0.0f);
  EXPECT_FALSE(detail::projectPoint(zeroNear, 0.0f, 0.0f, 0.0f).inView);
  EXPECT_FALSE(detail::projectPoint(zeroNear, 1e-3f, 0.0f, 0.0f).inView);
  EXPECT_TRUE(detail::projectPoint(zeroNear, 0.0f, 0.0f, -1e-30f).inView);
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressCamera);

}  // namespace
}  // namespace pbvr
