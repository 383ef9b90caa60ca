// Extreme sizes and aspect ratios (issue 21): a mesh of extent 1e-6 or 1e6
// renders like the unit-size mesh, a mesh of 1e4:1 needles like the box it was
// stretched from, and images of 1x4096 and 4096x1 pixels hold the needle.
#include <gtest/gtest.h>

#include <cstdint>

#include "pbvr/image_metrics.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/backends.hpp"

namespace pbvr {
namespace {

// The graded box (8^3 cubes, cell volumes over 4 decades, in [-1, 1]^3) with
// its coordinates multiplied by `scale` per axis; the fields are unchanged.
TetMesh scaledBox(double sx, double sy, double sz) {
  TetMesh mesh = makeGradedBoxMesh({.cubesPerAxis = 8});
  for (std::size_t i = 0; i < mesh.xyz.size(); i += 3) {
    mesh.xyz[i] *= sx;
    mesh.xyz[i + 1] *= sy;
    mesh.xyz[i + 2] *= sz;
  }
  return mesh;
}

RenderSettings smallFrame(std::uint64_t seed) {
  RenderSettings settings;
  settings.width = settings.height = 64;
  settings.subpixelLevel = 2;
  settings.particleBudget = 200'000;
  settings.seed = seed;
  return settings;
}

Image render(BackendKind backend, const TetMesh& mesh, const RenderSettings& settings,
             Projection projection = Projection::Perspective, double azimuth = 30.0,
             double elevation = 20.0) {
  const Scene scene(mesh.view(), "wave");
  TransferFunction tf = TransferFunction::preset("viridis", 0.7f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  Renderer renderer(backend);
  const Camera camera = Camera::frame(scene.bounds(), 1.0, azimuth, elevation, 30.0, projection);
  return renderer.render(scene, tf, camera, settings).image;
}

using StressScale = test::BackendTest;

// Paper mode's image does not depend on the mesh's scale: a cell's count is
// V / V_grid * p_max and the camera is framed on the bounds, so the particles
// are the same up to float rounding of their corners (1e-7 of the cell: a
// few particles move to the next subpixel or swap depth order).
TEST_P(StressScale, ExtentsOf1eMinus6And1e6RenderLikeTheUnitMesh) {
  const Image unit = render(GetParam(), scaledBox(1, 1, 1), smallFrame(1));
  const Image otherSeed = render(GetParam(), scaledBox(1, 1, 1), smallFrame(2));
  const double noise = compareImages(otherSeed, unit).rmse;
  EXPECT_GT(test::coverage(unit), 0.2);
  for (const double scale : {1e-6, 1e6}) {
    SCOPED_TRACE(scale);
    const Image scaled = render(GetParam(), scaledBox(scale, scale, scale), smallFrame(1));
    EXPECT_EQ(test::firstBadPixel(scaled), -1);
    EXPECT_LT(compareImages(scaled, unit).rmse, 0.1 * noise);
  }
}

// Cells 1e4 times longer in x than across, seen end-on (orthographic, along
// -x): the same volumes relative to the mesh's, the same y and z, depths in
// the same order, so the same image as the box they were stretched from.
TEST_P(StressScale, ANeedleMeshSeenEndOnRendersLikeItsBox) {
  const Image box =
      render(GetParam(), scaledBox(1, 1, 1), smallFrame(1), Projection::Orthographic, 90.0, 0.0);
  const Image otherSeed =
      render(GetParam(), scaledBox(1, 1, 1), smallFrame(2), Projection::Orthographic, 90.0, 0.0);
  const Image needles =
      render(GetParam(), scaledBox(1e4, 1, 1), smallFrame(1), Projection::Orthographic, 90.0, 0.0);
  EXPECT_EQ(validateMesh(scaledBox(1e4, 1, 1).view()).degenerateCells, 0);
  EXPECT_GT(test::coverage(box), 0.2);
  EXPECT_EQ(test::firstBadPixel(needles), -1);
  EXPECT_LT(compareImages(needles, box).rmse, 0.1 * compareImages(otherSeed, box).rmse);
}

// The needle along the image's long side of a 1x4096 (then 4096x1) image:
// framed with a 5% margin, it spans the middle 95% of the pixels; with an
// opaque TF, l = 1 and about 100 particles a pixel, each pixel it spans is
// hit (the chance that one is not is e^-100) and the ends are background.
TEST_P(StressScale, OnePixelWideImagesHoldTheNeedle) {
  for (const bool tall : {true, false}) {
    SCOPED_TRACE(tall ? "1x4096" : "4096x1");
    const TetMesh mesh = tall ? scaledBox(1, 1e4, 1) : scaledBox(1e4, 1, 1);
    const Scene scene(mesh.view(), "wave");
    RenderSettings settings;
    settings.width = tall ? 1 : 4096;
    settings.height = tall ? 4096 : 1;
    settings.subpixelLevel = 1;
    settings.particleBudget = 400'000;
    const Image image =
        test::renderFramed(GetParam(), scene, test::uniformTf({1.0f, 0.5f, 0.25f, 1.0f}), settings,
                           0.0, 0.0)
            .image;
    ASSERT_EQ(image.pixels.size(), 4096u);
    EXPECT_EQ(test::firstBadPixel(image), -1);
    for (int i = 0; i < 4096; ++i) {
      const float alpha = image.pixels[i].a;
      if (i >= 205 && i < 3891) {  // 5% to 95%
        ASSERT_EQ(alpha, 1.0f) << "pixel " << i;
      } else if (i < 41 || i >= 4055) {  // the first and last 1%
        ASSERT_EQ(alpha, 0.0f) << "pixel " << i;
      }
    }
  }
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressScale);

}  // namespace
}  // namespace pbvr
