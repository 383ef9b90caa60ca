// Image sizes and subpixel levels at their limits (issue 21): every level
// from 1 to 16 and a 1x1 image render; sizes and levels outside the settings'
// range are InvalidArgumentErrors; a frame whose subpixel buffer cannot fit
// the memory (16384x16384 at level 16: 512 GiB of keys) is an
// OutOfMemoryError raised before anything of the frame is allocated, its 4
// GiB image included.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "pbvr/error.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/allocation_limit.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

const TransferFunction& opaque() {
  static const TransferFunction tf = test::uniformTf({0.5f, 0.25f, 1.0f, 1.0f}, -1.0f, 1.0f);
  return tf;
}

using StressImageSize = test::BackendTest;

// Opacity-correct mode, whose expected image does not depend on l: the
// pixels at the centre look through 2 units of opaque volume (e^-27 of light
// gets through), so each of their l * l subpixels is hit, and every pixel's
// hit fraction is a whole number of subpixels.
TEST_P(StressImageSize, EverySubpixelLevelFrom1To16Renders) {
  const TetMesh mesh = test::xRampBox(3);
  const Scene scene(mesh.view(), "x");
  Renderer renderer(GetParam());
  RenderSettings settings;
  settings.width = settings.height = 8;
  settings.particleBudget = 4'000'000;
  settings.density = DensityModel::OpacityCorrect;
  settings.unitDistance = 0.5;
  const Camera camera = Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  for (int level = 1; level <= 16; ++level) {
    SCOPED_TRACE(level);
    settings.subpixelLevel = level;
    const Frame frame = renderer.render(scene, opaque(), camera, settings);
    EXPECT_FALSE(frame.stats.budgetCapped());
    EXPECT_EQ(test::firstBadPixel(frame.image), -1);
    for (const Rgba& p : frame.image.pixels) {
      const float hits = p.a * static_cast<float>(level * level);
      ASSERT_NEAR(hits, std::round(hits), 1e-3f);
    }
    for (int y = 3; y < 5; ++y)
      for (int x = 3; x < 5; ++x) EXPECT_EQ(frame.image.at(x, y).a, 1.0f);
  }
}

TEST_P(StressImageSize, AOnePixelImageRenders) {
  const TetMesh mesh = test::xRampBox(3);
  const Scene scene(mesh.view(), "x");
  RenderSettings settings;
  settings.width = settings.height = 1;
  settings.subpixelLevel = 1;
  settings.particleBudget = 10'000;
  const Image image = test::renderFramed(GetParam(), scene, opaque(), settings).image;
  ASSERT_EQ(image.pixels.size(), 1u);
  EXPECT_EQ(image.pixels[0].a, 1.0f);  // the box covers the image's centre
  EXPECT_EQ(image.pixels[0].b, 1.0f);
}

TEST(StressImageSize, SizesAndLevelsOutsideTheRangeAreInvalidArguments) {
  for (const auto& [width, height, level] :
       {std::array{0, 16, 1}, std::array{16, -1, 1}, std::array{32769, 16, 1},
        std::array{16, 16, 0}, std::array{16, 16, 17}}) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.subpixelLevel = level;
    EXPECT_THROW(settings.validate(), InvalidArgumentError)
        << width << "x" << height << " " << level;
  }
}

// Checked before any allocation: under a limit of 1 MiB on the calling
// thread (where the renderer allocates the image), the error is the memory
// check's, not a failed allocation's. The renderer renders the next frame.
TEST_P(StressImageSize, A16384SquareImageAtLevel16IsAnErrorBeforeAnyAllocation) {
  const TetMesh mesh = test::xRampBox(3);
  const Scene scene(mesh.view(), "x");
  Renderer renderer(GetParam());
  RenderSettings settings;
  settings.width = settings.height = 16384;
  settings.subpixelLevel = 16;
  settings.threads = 1;
  const Camera camera = Camera::frame(scene.bounds(), 1.0);
  try {
    const test::AllocationLimit limit(1 << 20);
    renderer.render(scene, opaque(), camera, settings);
    ADD_FAILURE() << "a 512 GiB subpixel buffer was accepted";
  } catch (const OutOfMemoryError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("lower the image size or the subpixel level"), std::string::npos)
        << message;
    EXPECT_EQ(message.find("could not be allocated"), std::string::npos) << message;
  }
  settings.width = settings.height = 16;
  settings.subpixelLevel = 2;
  EXPECT_GT(test::coverage(renderer.render(scene, opaque(), camera, settings).image), 0.1);
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressImageSize);

}  // namespace
}  // namespace pbvr
