// RenderSettings::region: a frame of part of the image holds that part of the
// whole frame, bit for bit, and costs only the cells that reach it. Every
// body runs on every built backend.
#include <gtest/gtest.h>

#include <string>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/keys.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

/// Pixels of `region` (inside `whole`) that differ from `part`, whose pixel
/// (x, y) is whole's (region.x + x, region.y + y); `inset` pixels at the
/// part's edges are not compared.
int differingPixels(const Image& whole, const Image& part, const PixelRect& region, int inset) {
  int differing = 0;
  for (int y = inset; y < region.height - inset; ++y)
    for (int x = inset; x < region.width - inset; ++x) {
      const Rgba& p = whole.at(region.x + x, region.y + y);
      const Rgba& q = part.at(x, y);
      if (p.r != q.r || p.g != q.g || p.b != q.b || p.a != q.a) ++differing;
    }
  return differing;
}

class Region : public test::BackendTest {};

TEST_P(Region, HoldsTheWholeFramesPixelsForEveryModeAndCostsOnlyItsCells) {
  const Scene scene(test::spxMesh().view(), "density");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  RenderSettings settings;
  settings.width = 200;
  settings.height = 150;
  settings.particleBudget = 1'000'000;
  settings.unitDistance = 0.05 * scene.bounds().radius();
  Renderer renderer(GetParam());
  // Perspective and orthographic; regions at a corner, inside, a one-pixel
  // column, and the whole image as a region.
  const PixelRect regions[] = {
      {0, 0, 64, 48}, {70, 40, 61, 53}, {150, 0, 1, 150}, {0, 0, 200, 150}};
  // Runs 6 and 7: opacity mode with the budget's cap binding, which scales a
  // region's candidates as the whole image's (the bounds are the image's).
  for (int run = 0; run < 8; ++run) {
    const auto classification = static_cast<Classification>(run % 3);
    settings.classification = classification;
    settings.density = run < 3 ? DensityModel::Paper : DensityModel::OpacityCorrect;
    settings.particleBudget = run < 6 ? 1'000'000 : 20'000;
    settings.depthEnhancement = classification == Classification::Pre;
    settings.gaussian = classification == Classification::Pixel;
    settings.subpixelLevel = 1 + run % 4;
    const Camera camera =
        Camera::frame(scene.bounds(), 200.0 / 150.0, 30.0 + 40.0 * run, 20.0, 30.0,
                      run % 2 == 0 ? Projection::Perspective : Projection::Orthographic);
    settings.region = {};
    const Frame whole = renderer.render(scene, tf, camera, settings);
    if (run < 6)
      ASSERT_EQ(whole.stats.densityScale, 1.0);
    else
      ASSERT_LT(whole.stats.densityScale, 1.0);
    for (const PixelRect& region : regions) {
      SCOPED_TRACE("run " + std::to_string(run) + ", region " + std::to_string(region.width) + "x" +
                   std::to_string(region.height) + " at " + std::to_string(region.x) + "," +
                   std::to_string(region.y));
      settings.region = region;
      const Frame part = renderer.render(scene, tf, camera, settings);
      ASSERT_EQ(part.image.width, region.width);
      ASSERT_EQ(part.image.height, region.height);
      EXPECT_EQ(part.stats.densityScale, whole.stats.densityScale);
      // The Gaussian reads a pixel's neighbours, clamped at the region's edges.
      EXPECT_EQ(differingPixels(whole.image, part.image, region, settings.gaussian ? 1 : 0), 0);
      const bool all = region.width == settings.width && region.height == settings.height;
      if (all) {
        EXPECT_EQ(part.stats.particlesGenerated, whole.stats.particlesGenerated);
      } else {
        // Cells that cannot reach the region draw nothing (opacity mode) or
        // are skipped (paper mode, whose counts do not depend on the view).
        const std::uint64_t drawn = part.stats.particlesGenerated - part.stats.particlesCulled;
        EXPECT_LT(drawn, whole.stats.particlesGenerated - whole.stats.particlesCulled);
        EXPECT_LT(part.stats.particlesProjected, whole.stats.particlesProjected);
      }
    }
  }
}

TEST_P(Region, OutsideTheImageOrEmptyIsRefusedAndPartsKeepTheWholeImage) {
  const Scene scene(test::spxMesh().view(), "density");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  RenderSettings settings;
  settings.width = 64;
  settings.height = 32;
  const Camera camera = Camera::frame(scene.bounds(), 2.0);
  Renderer renderer(GetParam());
  for (const PixelRect& bad :
       {PixelRect{0, 0, 65, 32}, PixelRect{-1, 0, 10, 10}, PixelRect{60, 30, 5, 2},
        PixelRect{3, 3, 0, 5}, PixelRect{3, 3, 5, 0}, PixelRect{3, 0, 0, 0}}) {
    settings.region = bad;
    EXPECT_THROW(renderer.render(scene, tf, camera, settings), InvalidArgumentError);
  }
  settings.region = {0, 0, 8, 8};
  DomainTotals domain;
  domain.totalVolume = scene.totalVolume();
  KeyFrame keys;
  EXPECT_THROW(renderer.renderKeys(scene, tf, camera, settings, domain, keys),
               InvalidArgumentError);
  // The renderer stays usable.
  settings.region = {8, 4, 16, 8};
  EXPECT_EQ(renderer.render(scene, tf, camera, settings).image.pixels.size(), 16u * 8u);
}

PBVR_INSTANTIATE_FOR_BACKENDS(Region);

}  // namespace
}  // namespace pbvr
