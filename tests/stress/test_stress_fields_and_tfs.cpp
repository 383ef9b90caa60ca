// Constant fields and transfer functions at their extremes (issue 21): a
// constant field renders its one colour (a TF range of zero width is an
// InvalidArgumentError); a TF transparent everywhere generates no particle
// at all and gives the background; one opaque everywhere keeps every
// candidate drawn (paper mode) and hides everything behind the nearest.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

TetMesh withConstantField(double value) {
  TetMesh mesh = test::xRampBox(4);
  mesh.fields = {{"c", std::vector<double>(static_cast<std::size_t>(mesh.pointCount()), value)}};
  return mesh;
}

RenderSettings frameOf(DensityModel density, Classification classification) {
  RenderSettings settings;
  settings.width = settings.height = 32;
  settings.subpixelLevel = 2;
  settings.particleBudget = 150'000;
  settings.density = density;
  settings.unitDistance = 0.5;
  settings.classification = classification;
  return settings;
}

constexpr DensityModel kDensities[] = {DensityModel::Paper, DensityModel::OpacityCorrect};

using StressFieldsAndTfs = test::BackendTest;

TEST(StressFieldsAndTfs, AConstantFieldHasNoRangeToSpan) {
  const TetMesh mesh = withConstantField(0.5);
  const Scene scene(mesh.view(), "c");
  EXPECT_EQ(scene.scalarMin(), scene.scalarMax());
  TransferFunction tf = TransferFunction::preset("rainbow");
  EXPECT_THROW(tf.setRange(scene.scalarMin(), scene.scalarMax()), InvalidArgumentError);
}

// Each particle's scalar is the constant up to the rounding of its weights
// (which sum to 1 within a few ulp), so each pixel is the TF's colour at the
// constant, times its hit fraction, over the black background: within 1e-5
// in every classification (a relative error of 1e-7 in the scalar is 2e-7 of
// the TF's range [c / 2, 3c / 2]), for a constant of 0.5 and one of 1e30.
TEST_P(StressFieldsAndTfs, AConstantFieldRendersItsOneColour) {
  for (const double value : {0.5, 1e30}) {
    SCOPED_TRACE(value);
    const TetMesh mesh = withConstantField(value);
    const Scene scene(mesh.view(), "c");
    TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
    tf.setRange(static_cast<float>(value * 0.5), static_cast<float>(value * 1.5));
    const Rgba colour = tf.evaluate(static_cast<float>(value));
    for (const DensityModel density : kDensities)
      for (const Classification classification :
           {Classification::Post, Classification::Pre, Classification::Pixel}) {
        SCOPED_TRACE(static_cast<int>(density) * 10 + static_cast<int>(classification));
        const Image image =
            test::renderFramed(GetParam(), scene, tf, frameOf(density, classification)).image;
        EXPECT_EQ(test::firstBadPixel(image), -1);
        EXPECT_GT(test::coverage(image), 0.2);
        // Pre-classification interpolates 8-bit colours: within 1/255 there.
        const float tolerance = classification == Classification::Pre ? 1.0f / 255 : 1e-5f;
        for (const Rgba& p : image.pixels) {
          ASSERT_NEAR(p.r, p.a * colour.r, tolerance);
          ASSERT_NEAR(p.g, p.a * colour.g, tolerance);
          ASSERT_NEAR(p.b, p.a * colour.b, tolerance);
        }
      }
  }
}

TEST_P(StressFieldsAndTfs, ATransparentTfGeneratesNoParticle) {
  const TetMesh mesh = test::xRampBox(4);
  const Scene scene(mesh.view(), "x");
  const TransferFunction clear = test::uniformTf({1.0f, 1.0f, 1.0f, 0.0f}, -1.0f, 1.0f);
  for (const DensityModel density : kDensities) {
    SCOPED_TRACE(static_cast<int>(density));
    RenderSettings settings = frameOf(density, Classification::Post);
    settings.background = {0.25f, 0.5f, 0.75f, 1.0f};
    const Frame frame = test::renderFramed(GetParam(), scene, clear, settings);
    EXPECT_EQ(frame.stats.expectedCandidates, 0.0);
    EXPECT_EQ(frame.stats.particlesGenerated, 0u);
    EXPECT_EQ(frame.stats.particlesEmitted, 0u);
    for (const Rgba& p : frame.image.pixels) {
      ASSERT_EQ(p.a, 0.0f);
      ASSERT_FLOAT_EQ(p.r, 0.25f);
      ASSERT_FLOAT_EQ(p.g, 0.5f);
      ASSERT_FLOAT_EQ(p.b, 0.75f);
    }
  }
}

// Paper mode: every cell's bound is 1, so the expected candidates are p_max
// and each drawn candidate is kept. Both modes: the pixels at the image's
// centre look through 2 units of opaque volume, so each of their subpixels
// holds a particle (paper: about 40 a subpixel; opacity-correct, opacity
// clamped to 0.999 over 0.5: e^-27 of light gets through).
TEST_P(StressFieldsAndTfs, AnOpaqueTfKeepsEveryCandidateAndCoversTheCentre) {
  const TetMesh mesh = test::xRampBox(4);
  const Scene scene(mesh.view(), "x");
  const TransferFunction opaque = test::uniformTf({0.5f, 0.5f, 0.5f, 1.0f}, -1.0f, 1.0f);
  for (const DensityModel density : kDensities) {
    SCOPED_TRACE(static_cast<int>(density));
    const Frame frame =
        test::renderFramed(GetParam(), scene, opaque, frameOf(density, Classification::Post));
    EXPECT_EQ(test::firstBadPixel(frame.image), -1);
    if (density == DensityModel::Paper) {
      EXPECT_NEAR(frame.stats.expectedCandidates, 150'000.0, 1e-6);
      EXPECT_EQ(frame.stats.particlesEmitted,
                frame.stats.particlesGenerated - frame.stats.particlesCulled);
    }
    for (int y = 14; y < 18; ++y)
      for (int x = 14; x < 18; ++x) EXPECT_EQ(frame.image.at(x, y).a, 1.0f) << x << ", " << y;
  }
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressFieldsAndTfs);

}  // namespace
}  // namespace pbvr
