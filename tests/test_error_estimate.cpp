// The progressive renderer's error estimate (issue 17): the standard error
// of the mean image, checked against the error it estimates, and the
// render-until loop's stop rules.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/progressive.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

struct SmallSpx : test::SpxRainbow {
  Camera camera;
  RenderSettings settings;
  explicit SmallSpx(DensityModel density) : SpxRainbow(0.5f) {
    settings.width = 48;
    settings.height = 36;
    settings.particleBudget = 60'000;
    settings.density = density;
    settings.unitDistance = 0.3;
    camera = Camera::frame(scene.bounds(), 48.0 / 36.0, 30.0, 20.0);
  }
};

// The expected image, approximated by the mean of many frames with other
// seeds; `noise` receives that mean's own estimated RMSE.
Image expectedImage(const SmallSpx& s, int frames, double* noise) {
  ProgressiveRenderer long_(BackendKind::Cpu);
  RenderSettings settings = s.settings;
  settings.seed = 1'000'000;
  for (int k = 0; k < frames; ++k) long_.renderNext(s.scene, s.tf, s.camera, settings);
  *noise = long_.estimatedRmse();
  return long_.average();
}

void expectTheEstimateTracksTheError(DensityModel density) {
  const SmallSpx s(density);
  double expectedNoise = 0.0;
  const Image expected = expectedImage(s, 1024, &expectedNoise);
  ProgressiveRenderer run(BackendKind::Cpu);
  EXPECT_TRUE(std::isnan(run.estimatedRmse()));
  for (int frames = 1; frames <= 64; ++frames) {
    run.renderNext(s.scene, s.tf, s.camera, s.settings);
    EXPECT_EQ(run.lastStats().framesAccumulated, frames);
    if (frames == 1) {
      EXPECT_TRUE(std::isnan(run.lastStats().estimatedRmse));
      continue;
    }
    EXPECT_EQ(run.lastStats().estimatedRmse, run.estimatedRmse());
    if (frames != 4 && frames != 8 && frames != 16 && frames != 32 && frames != 64) continue;
    // The true error against the long run's mean includes that mean's noise.
    const double measured = compareImages(run.average(), expected).rmse;
    const double estimated = std::hypot(run.estimatedRmse(), expectedNoise);
    EXPECT_NEAR(estimated / measured, 1.0, 0.2)
        << frames << " frames: estimated " << estimated << ", measured " << measured;
  }
}

TEST(ErrorEstimate, TracksTheErrorOfTheMeanImageInPaperMode) {
  expectTheEstimateTracksTheError(DensityModel::Paper);
}

TEST(ErrorEstimate, TracksTheErrorOfTheMeanImageInOpacityMode) {
  expectTheEstimateTracksTheError(DensityModel::OpacityCorrect);
}

TEST(ErrorEstimate, FallsAsOneOverTheSquareRootOfTheFrames) {
  const SmallSpx s(DensityModel::OpacityCorrect);
  ProgressiveRenderer run(BackendKind::Cpu);
  double at8 = 0.0;
  for (int frames = 1; frames <= 32; ++frames) {
    run.renderNext(s.scene, s.tf, s.camera, s.settings);
    if (frames == 8) at8 = run.estimatedRmse();
  }
  EXPECT_NEAR(run.estimatedRmse() / at8, 0.5, 0.1);  // 4x the frames: half the error
}

TEST(RenderUntil, StopsAtTheTargetErrorTheTimeBudgetOrTheFrameLimit) {
  const SmallSpx s(DensityModel::OpacityCorrect);
  ProgressiveRenderer run(BackendKind::Cpu);
  StopReason reason = StopReason::Frames;
  run.renderUntil(s.scene, s.tf, s.camera, s.settings, {.targetRmse = 0.01, .maxFrames = 100000},
                  &reason);
  EXPECT_EQ(reason, StopReason::TargetError);
  EXPECT_LT(run.estimatedRmse(), 0.01);
  EXPECT_GE(run.frameCount(), 4);
  const int frames = run.frameCount();

  // A target below what 12 frames reach: the frame limit stops it.
  ProgressiveRenderer limited(BackendKind::Cpu);
  limited.renderUntil(s.scene, s.tf, s.camera, s.settings, {.targetRmse = 1e-6, .maxFrames = 12},
                      &reason);
  EXPECT_EQ(reason, StopReason::Frames);
  EXPECT_EQ(limited.frameCount(), 12);

  ProgressiveRenderer timed(BackendKind::Cpu);
  timed.renderUntil(s.scene, s.tf, s.camera, s.settings,
                    {.targetRmse = 1e-6, .timeBudgetMs = 30.0, .maxFrames = 100000}, &reason);
  EXPECT_EQ(reason, StopReason::TimeBudget);
  EXPECT_GE(timed.frameCount(), 2);
  EXPECT_LT(timed.frameCount(), 100000);
  EXPECT_STREQ(stopReasonName(StopReason::TargetError), "target_error");

  EXPECT_THROW(run.renderUntil(s.scene, s.tf, s.camera, s.settings, {.targetRmse = -1.0}),
               InvalidArgumentError);
  EXPECT_THROW(run.renderUntil(s.scene, s.tf, s.camera, s.settings, {.maxFrames = 0}),
               InvalidArgumentError);
  EXPECT_EQ(run.frameCount(), frames);  // a refused call leaves the run
}

}  // namespace
}  // namespace pbvr
