// Particle budgets at their extremes (issue 21): p_max = 0 draws nothing, 1
// draws one candidate on average, 2^33 is streamed (the CPU bins at most 2^24
// candidates a pass, the GPU keeps no per-candidate array), and a million
// particles in one subpixel leave one pixel hit.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <cstdint>

#include "pbvr/mesh_generators.hpp"
#include "pbvr/renderer.hpp"
#include "stress/stress_support.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

const TransferFunction& opaque() {
  static const TransferFunction tf = test::uniformTf({0.5f, 0.25f, 1.0f, 1.0f}, -1.0f, 1.0f);
  return tf;
}

RenderSettings tinyFrame(std::uint64_t budget) {
  RenderSettings settings;
  settings.width = settings.height = 9;
  settings.subpixelLevel = 1;
  settings.particleBudget = budget;
  return settings;
}

// The process's peak resident memory so far, in bytes (Linux: ru_maxrss in KiB).
std::uint64_t peakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;
}

using StressBudget = test::BackendTest;

TEST_P(StressBudget, ABudgetOfZeroDrawsNothing) {
  const TetMesh mesh = test::xRampBox(3);
  const Scene scene(mesh.view(), "x");
  for (const DensityModel density : {DensityModel::Paper, DensityModel::OpacityCorrect}) {
    SCOPED_TRACE(static_cast<int>(density));
    RenderSettings settings = tinyFrame(0);
    settings.density = density;
    const Frame frame = test::renderFramed(GetParam(), scene, opaque(), settings);
    EXPECT_EQ(frame.stats.particlesGenerated, 0u);
    EXPECT_EQ(test::coverage(frame.image), 0.0);
    EXPECT_EQ(test::firstBadPixel(frame.image), -1);
  }
}

// With an opaque TF the expected total is exactly p_max: over 400 seeds the
// mean count of p_max = 1 is 1 with a standard error of 1 / sqrt(400) = 0.05
// (Poisson counts: variance = mean); 5 standard errors is the bound.
TEST_P(StressBudget, ABudgetOfOneDrawsOneCandidateOnAverage) {
  const TetMesh mesh = test::xRampBox(3);
  const Scene scene(mesh.view(), "x");
  Renderer renderer(GetParam());
  const Camera camera = Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  RenderSettings settings = tinyFrame(1);
  std::uint64_t total = 0;
  Frame frame;
  for (int seed = 1; seed <= 400; ++seed) {
    settings.seed = static_cast<std::uint64_t>(seed);
    renderer.render(scene, opaque(), camera, settings, frame);
    ASSERT_EQ(test::firstBadPixel(frame.image), -1);
    ASSERT_LE(frame.stats.particlesProjected, frame.stats.particlesGenerated);
    total += frame.stats.particlesGenerated;
  }
  EXPECT_NEAR(static_cast<double>(total) / 400.0, 1.0, 0.25);
}

// 2^33 candidates with the camera looking away from the mesh: paper mode
// draws each cell's count (64-bit, summed past 2^32) and skips the cells
// outside the view without drawing their candidates, so the frame is fast
// and shows that nothing per candidate is allocated: 2^33 of anything would
// be 8 GiB at least, the peak memory grows by less than 1 GiB.
TEST_P(StressBudget, ABudgetOf2To33IsStreamedNotAllocated) {
  const TetMesh mesh = test::xRampBox(3);
  const Scene scene(mesh.view(), "x");
  Camera away;
  away.eye = {0.0, 0.0, 5.0};
  away.target = {0.0, 0.0, 10.0};
  const std::uint64_t budget = 1ull << 33;
  const std::uint64_t peakBefore = peakResidentBytes();
  Renderer renderer(GetParam());
  const Frame frame = renderer.render(scene, opaque(), away, tinyFrame(budget));
  EXPECT_LT(peakResidentBytes() - peakBefore, 1ull << 30);
  // Poisson counts: the total's standard deviation is sqrt(2^33) = 92682.
  EXPECT_NEAR(static_cast<double>(frame.stats.particlesGenerated), static_cast<double>(budget),
              5.0 * std::sqrt(static_cast<double>(budget)));
  EXPECT_EQ(frame.stats.particlesCulled, frame.stats.particlesGenerated);
  EXPECT_EQ(frame.stats.particlesProjected, 0u);
  EXPECT_EQ(test::coverage(frame.image), 0.0);
}

// A box of 2e-4 at the origin seen from z = 10 on a 9x9 image at l = 1: the
// centre pixel spans 0.6 there, so all of the box's million particles land
// in its one subpixel. The nearest wins: that pixel has the TF's colour,
// every other is background.
TEST_P(StressBudget, AMillionParticlesInOneSubpixel) {
  TetMesh mesh = test::xRampBox(2);
  for (double& v : mesh.xyz) v *= 1e-4;
  const Scene scene(mesh.view(), "x");
  Camera camera;
  camera.eye = {0.0, 0.0, 10.0};
  camera.fitDepthRange(scene.bounds());
  Renderer renderer(GetParam());
  const Frame frame = renderer.render(scene, opaque(), camera, tinyFrame(1'000'000));
  EXPECT_NEAR(static_cast<double>(frame.stats.particlesProjected), 1e6, 5e3);
  EXPECT_EQ(frame.stats.particlesProjected, frame.stats.particlesGenerated);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x) {
      const Rgba& p = frame.image.at(x, y);
      if (x == 4 && y == 4) {
        EXPECT_EQ(p.a, 1.0f);
        EXPECT_EQ(p.r, 0.5f);
        EXPECT_EQ(p.g, 0.25f);
        EXPECT_EQ(p.b, 1.0f);
      } else {
        EXPECT_EQ(p.a, 0.0f) << x << ", " << y;
      }
    }
}

PBVR_INSTANTIATE_FOR_BACKENDS(StressBudget);

}  // namespace
}  // namespace pbvr
