// Whole frames through the public API. Every body runs on every built backend.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

using test::BackendTest;

struct ImageSummary {
  double coverage = 0.0;  // mean alpha
  double meanR = 0.0, meanG = 0.0, meanB = 0.0;
  double centroidX = 0.0, centroidY = 0.0;  // alpha-weighted, in [0, 1]
  int nonFinite = 0;
};

ImageSummary summarize(const Image& image) {
  ImageSummary s;
  double alphaSum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgba& p = image.at(x, y);
      if (!std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b) || !std::isfinite(p.a))
        ++s.nonFinite;
      alphaSum += p.a;
      s.meanR += p.r;
      s.meanG += p.g;
      s.meanB += p.b;
      s.centroidX += p.a * (x + 0.5) / image.width;
      s.centroidY += p.a * (y + 0.5) / image.height;
    }
  const double n = static_cast<double>(image.width) * image.height;
  s.coverage = alphaSum / n;
  s.meanR /= n;
  s.meanG /= n;
  s.meanB /= n;
  s.centroidX /= alphaSum;
  s.centroidY /= alphaSum;
  return s;
}

bool identical(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) return false;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgba &p = a.pixels[i], &q = b.pixels[i];
    if (p.r != q.r || p.g != q.g || p.b != q.b || p.a != q.a) return false;
  }
  return true;
}

struct SpxFrame : test::SpxRainbow {
  RenderSettings settings;
  Camera camera;

  SpxFrame() : SpxRainbow(0.8f) {
    settings.width = 160;
    settings.height = 120;
    settings.subpixelLevel = 2;
    settings.particleBudget = 400'000;
    camera = Camera::frame(scene.bounds(), 160.0 / 120.0, 30.0, 20.0);
  }
};

class Render : public BackendTest {};

TEST_P(Render, SpxImageStatistics) {
  SpxFrame f;
  Renderer renderer(GetParam());
  const Frame frame = renderer.render(f.scene, f.tf, f.camera, f.settings);
  EXPECT_EQ(frame.stats.backend, std::string(backendName(GetParam())));
  EXPECT_EQ(frame.stats.cells, 12936);
  EXPECT_EQ(frame.stats.cellsSkipped, 1);  // spx.inp has one tet with a repeated vertex
  EXPECT_EQ(f.scene.check().negativeCells, 12924);
  // The budget weighted by the cells' largest opacities, met within 5 sigma
  // (Poisson counts: the variance is the mean).
  const double expected = frame.stats.expectedCandidates;
  EXPECT_GT(expected, 0.05 * 400'000.0);  // the TF is transparent over much of the mesh
  EXPECT_LT(expected, 400'000.0);
  EXPECT_NEAR(static_cast<double>(frame.stats.particlesGenerated), expected,
              5.0 * std::sqrt(expected));
  EXPECT_EQ(frame.stats.particlesCulled, 0u);  // the mesh is framed
  EXPECT_GT(frame.stats.particlesEmitted, 0u);
  EXPECT_LT(frame.stats.particlesEmitted, frame.stats.particlesGenerated);
  EXPECT_EQ(frame.stats.particlesProjected, frame.stats.particlesEmitted);  // all in view

  const ImageSummary s = summarize(frame.image);
  EXPECT_EQ(s.nonFinite, 0);
  EXPECT_GT(s.coverage, 0.05);  // the mesh covers a good part of the framed image
  EXPECT_LT(s.coverage, 0.9);
  EXPECT_NEAR(s.centroidX, 0.5, 0.15);  // and sits near its centre
  EXPECT_NEAR(s.centroidY, 0.5, 0.15);
  for (const Rgba& p : frame.image.pixels) {
    ASSERT_GE(p.r, 0.0f);
    ASSERT_LE(p.r, 1.0f);
    ASSERT_GE(p.a, 0.0f);
    ASSERT_LE(p.a, 1.0f);
  }
}

TEST_P(Render, SameSeedGivesABitIdenticalImage) {
  SpxFrame f;
  Renderer renderer(GetParam());
  const Frame a = renderer.render(f.scene, f.tf, f.camera, f.settings);
  const Frame b = renderer.render(f.scene, f.tf, f.camera, f.settings);
  EXPECT_TRUE(identical(a.image, b.image));
  EXPECT_EQ(a.stats.particlesEmitted, b.stats.particlesEmitted);
  f.settings.seed = 2;
  const Frame c = renderer.render(f.scene, f.tf, f.camera, f.settings);
  EXPECT_FALSE(identical(a.image, c.image));
}

TEST_P(Render, ImageDoesNotDependOnThreadCount) {
  SpxFrame f;
  Renderer renderer(GetParam());
  f.settings.threads = 1;
  const Frame one = renderer.render(f.scene, f.tf, f.camera, f.settings);
  for (int threads : {2, 3, 8}) {
    f.settings.threads = threads;
    EXPECT_TRUE(identical(one.image, renderer.render(f.scene, f.tf, f.camera, f.settings).image))
        << threads << " threads";
  }
}

TEST_P(Render, EmissionRateEqualsOpacity) {
  SpxFrame f;
  f.tf = TransferFunction({{1, 1, 1, 0.3f}, {1, 1, 1, 0.3f}}, 0.0f, 1.0f);
  Renderer renderer(GetParam());
  const Frame frame = renderer.render(f.scene, f.tf, f.camera, f.settings);
  // Every cell's bound is 0.3: 0.3 p_max candidates, each kept (0.3 / 0.3),
  // so the emitted particles are those of p_max candidates kept with 0.3.
  const double budget = static_cast<double>(f.settings.particleBudget);
  EXPECT_NEAR(frame.stats.expectedCandidates, 0.3 * budget, 12936 / 65536.0);  // fixed point
  EXPECT_EQ(frame.stats.particlesEmitted, frame.stats.particlesGenerated);
  EXPECT_NEAR(static_cast<double>(frame.stats.particlesEmitted), 0.3 * budget,
              5.0 * std::sqrt(0.3 * budget));
}

TEST_P(Render, MeanTotalIsTheBudget) {
  SpxFrame f;
  f.tf = TransferFunction({{1, 1, 1, 1.0f}, {1, 1, 1, 1.0f}}, 0.0f, 1.0f);  // opaque: bound 1
  f.settings.particleBudget = 50'000;
  f.settings.width = f.settings.height = 16;
  Renderer renderer(GetParam());
  constexpr int kSeeds = 30;
  double mean = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    f.settings.seed = seed;
    mean += static_cast<double>(
                renderer.render(f.scene, f.tf, f.camera, f.settings).stats.particlesGenerated) /
            kSeeds;
  }
  EXPECT_NEAR(mean, 50'000.0, 5.0 * std::sqrt(50'000.0 / kSeeds));
}

TEST_P(Render, NearestParticleWins) {
  const TetMesh mesh = test::frontAndBackTets();
  const Scene scene(mesh.view(), "s");
  // Blue at 0 (back tet), red at 1 (front tet), both fully opaque.
  const TransferFunction tf({{0, 0, 1, 1}, {1, 0, 0, 1}}, 0.0f, 1.0f);
  Camera camera;
  camera.eye = {0, 0, 10};
  camera.target = {0, 0, 0};
  camera.fovYDegrees = 20;
  camera.nearPlane = 1;
  camera.farPlane = 20;
  RenderSettings settings;
  settings.width = settings.height = 16;
  settings.subpixelLevel = 1;
  settings.particleBudget = 2'000'000;  // every subpixel of both tets is hit
  settings.background = {0, 0, 0, 1};
  Renderer renderer(GetParam());
  const Image image = renderer.render(scene, tf, camera, settings).image;
  // The central pixels see both tets; only the front (red) one may show.
  for (int y = 7; y <= 8; ++y)
    for (int x = 7; x <= 8; ++x) {
      EXPECT_FLOAT_EQ(image.at(x, y).r, 1.0f) << x << "," << y;
      EXPECT_FLOAT_EQ(image.at(x, y).b, 0.0f) << x << "," << y;
      EXPECT_FLOAT_EQ(image.at(x, y).a, 1.0f) << x << "," << y;
    }
}

TEST_P(Render, EveryClassificationAndFilterGivesASaneImage) {
  SpxFrame f;
  Renderer renderer(GetParam());
  const ImageSummary post = summarize(renderer.render(f.scene, f.tf, f.camera, f.settings).image);
  for (Classification c : {Classification::Pre, Classification::Pixel}) {
    f.settings.classification = c;
    const ImageSummary s = summarize(renderer.render(f.scene, f.tf, f.camera, f.settings).image);
    EXPECT_EQ(s.nonFinite, 0);
    // Same opacity per particle, so nearly the same coverage.
    EXPECT_NEAR(s.coverage, post.coverage, 0.1 * post.coverage);
  }
  f.settings.classification = Classification::Post;
  f.settings.depthEnhancement = true;
  const ImageSummary depth = summarize(renderer.render(f.scene, f.tf, f.camera, f.settings).image);
  EXPECT_LT(depth.meanR + depth.meanG + depth.meanB, post.meanR + post.meanG + post.meanB);
  f.settings.depthEnhancement = false;
  f.settings.gaussian = true;
  const ImageSummary blurred =
      summarize(renderer.render(f.scene, f.tf, f.camera, f.settings).image);
  EXPECT_EQ(blurred.nonFinite, 0);
  EXPECT_NEAR(blurred.coverage, post.coverage, 0.02 * post.coverage);  // a filter keeps the mean
}

TEST_P(Render, BadInputThrowsAndTheRendererStaysUsable) {
  SpxFrame f;
  Renderer renderer(GetParam());
  RenderSettings bad = f.settings;
  bad.subpixelLevel = 0;
  EXPECT_THROW(renderer.render(f.scene, f.tf, f.camera, bad), InvalidArgumentError);
  bad = f.settings;
  bad.width = -4;
  EXPECT_THROW(renderer.render(f.scene, f.tf, f.camera, bad), InvalidArgumentError);
  bad = f.settings;
  bad.particleBudget = RenderSettings::kMaxParticleBudget + 1;
  EXPECT_THROW(renderer.render(f.scene, f.tf, f.camera, bad), InvalidArgumentError);
  bad = f.settings;
  bad.threads = RenderSettings::kMaxThreads + 1;
  EXPECT_THROW(renderer.render(f.scene, f.tf, f.camera, bad), InvalidArgumentError);
  bad = f.settings;
  bad.imageMemory = static_cast<ImageMemory>(7);
  EXPECT_THROW(renderer.render(f.scene, f.tf, f.camera, bad), InvalidArgumentError);
  Camera camera = f.camera;
  camera.eye = camera.target;
  EXPECT_THROW(renderer.render(f.scene, f.tf, camera, f.settings), InvalidArgumentError);
  const Frame frame = renderer.render(f.scene, f.tf, f.camera, f.settings);
  EXPECT_GT(frame.stats.particlesEmitted, 0u);
}

// Refused before anything is allocated, the 16 GiB host image of the CPU
// backend included.
TEST_P(Render, ASubpixelBufferBeyondMemoryIsAClearErrorAndTheRendererStaysUsable) {
  SpxFrame f;
  Renderer renderer(GetParam());
  RenderSettings huge = f.settings;
  huge.width = huge.height = 32768;
  huge.subpixelLevel = 16;  // 2 TiB of subpixel keys
  huge.imageMemory = ImageMemory::Device;
  try {
    renderer.render(f.scene, f.tf, f.camera, huge);
    ADD_FAILURE() << "no error for 2 TiB of subpixel keys";
  } catch (const OutOfMemoryError& error) {
    EXPECT_NE(std::string(error.what()).find("subpixel buffer"), std::string::npos) << error.what();
  }
  const Frame frame = renderer.render(f.scene, f.tf, f.camera, f.settings);
  EXPECT_GT(frame.stats.particlesProjected, 0u);
}

TEST_P(Render, ReusedFrameEqualsAFreshOne) {
  SpxFrame f;
  Renderer renderer(GetParam());
  Frame reused = renderer.render(f.scene, f.tf, f.camera, f.settings);
  f.settings.seed = 9;
  const Frame fresh = renderer.render(f.scene, f.tf, f.camera, f.settings);
  renderer.render(f.scene, f.tf, f.camera, f.settings, reused);
  EXPECT_TRUE(identical(reused.image, fresh.image));
  EXPECT_EQ(reused.stats.stageMs.size(), fresh.stats.stageMs.size());  // not appended to
  f.settings.width = 40;                                               // a new size reallocates
  renderer.render(f.scene, f.tf, f.camera, f.settings, reused);
  EXPECT_EQ(reused.image.pixels.size(), 40u * 120u);
}

TEST_P(Render, UntimedStagesGiveTheSameImageAndNoStageTimes) {
  SpxFrame f;
  Renderer renderer(GetParam());
  for (const ImageMemory memory : {ImageMemory::Host, ImageMemory::Device}) {
    f.settings.imageMemory = memory;
    f.settings.stageTimes = true;
    const Frame timed = renderer.render(f.scene, f.tf, f.camera, f.settings);
    EXPECT_GT(timed.stats.stageMs.size(), 2u);
    // Now: the next frame renders into the same GPU memory.
    const Image timedImage = hostImage(timed);
    f.settings.stageTimes = false;
    // Twice: the second frame keeps the budget and the empty pixels of the first.
    for (int frame = 0; frame < 2; ++frame) {
      const Frame untimed = renderer.render(f.scene, f.tf, f.camera, f.settings);
      EXPECT_TRUE(untimed.stats.stageMs.empty());
      EXPECT_GT(untimed.stats.totalMs, 0.0);
      EXPECT_EQ(untimed.stats.particlesProjected, timed.stats.particlesProjected);
      EXPECT_TRUE(identical(hostImage(untimed), timedImage));
    }
  }
}

PBVR_INSTANTIATE_FOR_BACKENDS(Render);

TEST(Backends, AskingForAMissingBackendIsAClearError) {
  if (cudaAvailable()) GTEST_SKIP() << "a CUDA device is present";
  EXPECT_THROW(Renderer(BackendKind::Cuda), BackendUnavailableError);
  EXPECT_EQ(Renderer(BackendKind::Auto).backend(), BackendKind::Cpu);
  EXPECT_THROW(parseBackendKind("gpu"), InvalidArgumentError);
}

}  // namespace
}  // namespace pbvr
