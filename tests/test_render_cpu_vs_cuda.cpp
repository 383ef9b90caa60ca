// CPU and CUDA backends render the same image.
//
// Agreement bound: bit-identical. Both backends draw the same counter-based
// random numbers, run the same core functions, and the CUDA code is compiled
// with --fmad=false, so every float operation rounds the same way; the
// z-buffer minimum does not depend on arrival order.
#include <gtest/gtest.h>

#include <cmath>

#include "pbvr/camera.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

struct Difference {
  int pixels = 0;
  double maxAbs = 0.0;
};

Difference compare(const Image& a, const Image& b) {
  Difference d;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgba &p = a.pixels[i], &q = b.pixels[i];
    const double m = std::max(
        {std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)});
    if (m > 0.0) ++d.pixels;
    d.maxAbs = std::max(d.maxAbs, m);
  }
  return d;
}

TEST(CpuVsCuda, SameImageForEveryClassificationAndDensityModel) {
  if (!cudaAvailable()) GTEST_SKIP() << "no CUDA device (or built without CUDA)";
  const Scene scene(test::spxMesh().view(), "density");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.8f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  RenderSettings settings;
  settings.width = 320;
  settings.height = 240;
  settings.subpixelLevel = 3;
  settings.particleBudget = 2'000'000;
  const Camera camera = Camera::frame(scene.bounds(), 320.0 / 240.0, 30.0, 20.0);
  Renderer cpu(BackendKind::Cpu), cuda(BackendKind::Cuda);
  for (int run = 0; run < 6; ++run) {
    // Both density models; the last opacity run has a budget that binds, so
    // the scale from the exact fixed-point sum is compared too.
    const auto c = static_cast<Classification>(run % 3);
    settings.classification = c;
    settings.density = run < 3 ? DensityModel::Paper : DensityModel::OpacityCorrect;
    settings.unitDistance = 0.05 * scene.bounds().radius();
    if (run == 5) settings.particleBudget = 100'000;
    settings.depthEnhancement = c == Classification::Pre;
    settings.gaussian = c == Classification::Pixel;
    const Frame a = cpu.render(scene, tf, camera, settings);
    const Frame b = cuda.render(scene, tf, camera, settings);
    SCOPED_TRACE(run);
    EXPECT_EQ(a.stats.expectedCandidates, b.stats.expectedCandidates);
    EXPECT_EQ(a.stats.densityScale, b.stats.densityScale);
    EXPECT_EQ(a.stats.particlesGenerated, b.stats.particlesGenerated);
    EXPECT_EQ(a.stats.particlesEmitted, b.stats.particlesEmitted);
    EXPECT_EQ(a.stats.particlesProjected, b.stats.particlesProjected);
    const Difference d = compare(a.image, b.image);
    EXPECT_EQ(d.pixels, 0) << "classification " << static_cast<int>(c) << ": max difference "
                           << d.maxAbs;
  }
}

}  // namespace
}  // namespace pbvr
