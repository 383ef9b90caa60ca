// StopRule::adaptive: frames of regions where the error is, each pixel the
// mean of the frames it got, every one of them a whole frame's pixel.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/renderer.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

struct AdaptiveSetup : test::SpxRainbow {
  Camera camera;
  RenderSettings settings;
  // Wide, so that the mesh leaves blocks of background at the sides.
  AdaptiveSetup() : SpxRainbow(0.5f) {
    settings.width = 128;
    settings.height = 48;
    settings.density = DensityModel::OpacityCorrect;
    settings.unitDistance = 0.05 * scene.bounds().radius();
    settings.particleBudget = 1ull << 30;
    settings.seed = 5;
    settings.threads = 2;
    camera = Camera::frame(scene.bounds(), 128.0 / 48.0, 30.0, 20.0);
  }
};

// What ProgressiveRenderer's running mean gives for the frames `chosen` (a
// bit mask over `frames`) of pixel i, channel k: the sum in double, in frame
// order, times 1 / count.
float meanOf(const std::vector<Image>& frames, std::uint32_t chosen, std::size_t i, int k) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if ((chosen >> f & 1u) == 0) continue;
    const Rgba& p = frames[f].pixels[i];
    sum += k == 0 ? p.r : k == 1 ? p.g : k == 2 ? p.b : p.a;
    ++count;
  }
  return static_cast<float>(sum * (1.0 / count));
}

TEST(Adaptive, EachPixelIsTheMeanOfTheWholeFramesItGot) {
  AdaptiveSetup s;
  constexpr int kFrames = 16;
  ProgressiveRenderer run(BackendKind::Cpu);
  StopReason reason = StopReason::TargetError;
  const Image& average = run.renderUntil(s.scene, s.tf, s.camera, s.settings,
                                         {.maxFrames = kFrames, .adaptive = true}, &reason);
  EXPECT_EQ(reason, StopReason::Frames);
  ASSERT_EQ(run.frameCount(), kFrames);
  ASSERT_GT(run.regionFrameCount(), 0);
  EXPECT_LE(run.regionFrameCount(), kFrames - 4 - 1);  // 4 first, and every 8th whole

  Renderer renderer(BackendKind::Cpu);
  std::vector<Image> frames;
  for (int k = 0; k < kFrames; ++k) {
    RenderSettings frameSettings = s.settings;
    frameSettings.seed = s.settings.seed + k;
    frames.push_back(renderer.render(s.scene, s.tf, s.camera, frameSettings).image);
  }
  // The run's blocks are 16 x 16 pixels here (16 at least, at most 16 along
  // the longer side): find, for each, the set of frames (the first 4 always
  // in it) whose mean every pixel of the block holds, bit for bit.
  constexpr int kBlock = 16;
  int blocksDrawn = 0, blocksRefined = 0;  // refined: given frames after the first 4
  for (int by = 0; by < s.settings.height; by += kBlock)
    for (int bx = 0; bx < s.settings.width; bx += kBlock) {
      bool found = false;
      for (std::uint32_t rest = 0; rest < (1u << (kFrames - 4)) && !found; ++rest) {
        const std::uint32_t chosen = 0xFu | rest << 4;
        bool all = true;
        for (int y = by; y < by + kBlock && all; ++y)
          for (int x = bx; x < bx + kBlock && all; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * s.settings.width + x;
            const Rgba& p = average.pixels[i];
            all = p.r == meanOf(frames, chosen, i, 0) && p.g == meanOf(frames, chosen, i, 1) &&
                  p.b == meanOf(frames, chosen, i, 2) && p.a == meanOf(frames, chosen, i, 3);
          }
        if (all) {
          found = true;
          // A block of background holds the mean of any frames (0): the
          // blocks the mesh covers say which frames rendered it.
          bool drawn = false;
          for (int y = by; y < by + kBlock; ++y)
            for (int x = bx; x < bx + kBlock; ++x)
              drawn =
                  drawn || average.pixels[static_cast<std::size_t>(y) * s.settings.width + x].a > 0;
          if (drawn) {
            ++blocksDrawn;
            if (std::popcount(chosen) > 4) ++blocksRefined;
          }
        }
      }
      EXPECT_TRUE(found) << "block at " << bx << "," << by;
    }
  // Here the regions are the rectangle around the mesh: its blocks got every
  // frame, the background's only whole frames.
  EXPECT_GT(blocksDrawn, 0);
  EXPECT_EQ(blocksRefined, blocksDrawn);
}

// More frames where the noise is: the mean still converges to the whole
// frames' expected image, and the estimate is that error's.
TEST(Adaptive, ConvergesToTheExpectedImage) {
  AdaptiveSetup s;
  ProgressiveRenderer uniform(BackendKind::Cpu);
  RenderSettings many = s.settings;
  many.seed = 1000;  // frames independent of the adaptive run's
  uniform.renderUntil(s.scene, s.tf, s.camera, many, {.maxFrames = 256});
  ProgressiveRenderer adaptive(BackendKind::Cpu);
  adaptive.renderUntil(s.scene, s.tf, s.camera, s.settings,
                       {.targetRmse = 0.01, .maxFrames = 1000, .adaptive = true});
  EXPECT_GT(adaptive.regionFrameCount(), 0);
  EXPECT_LT(adaptive.estimatedRmse(), 0.01);
  // The difference's variance: the adaptive mean's and the 256 frames'.
  const double expected = std::hypot(adaptive.estimatedRmse(), uniform.estimatedRmse());
  const double measured = compareImages(adaptive.average(), uniform.average()).rmse;
  EXPECT_NEAR(measured, expected, 0.2 * expected);
}

TEST(Adaptive, OnlyWholeFramesWithinARegionOfTheUsersOwn) {
  AdaptiveSetup s;
  s.settings.region = {32, 0, 64, 48};
  ProgressiveRenderer run(BackendKind::Cpu);
  run.renderUntil(s.scene, s.tf, s.camera, s.settings, {.maxFrames = 12, .adaptive = true});
  EXPECT_EQ(run.frameCount(), 12);
  EXPECT_EQ(run.regionFrameCount(), 0);
  EXPECT_EQ(run.average().width, 64);
}

}  // namespace
}  // namespace pbvr
