// Progressive frames: the running mean and when it restarts.
#include <gtest/gtest.h>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/renderer.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

struct SpxSetup : test::SpxRainbow {
  Camera camera;
  RenderSettings settings;
  SpxSetup() : SpxRainbow(0.5f) {
    settings.width = settings.height = 40;
    settings.particleBudget = 50'000;
    settings.seed = 11;
    settings.threads = 2;
    camera = Camera::frame(scene.bounds(), 1.0);
  }
};

TEST(Progressive, TheMeanOfFramesWithConsecutiveSeeds) {
  SpxSetup s;
  ProgressiveRenderer progressive(BackendKind::Cpu);
  Renderer single(BackendKind::Cpu);
  std::vector<double> sum(40 * 40, 0.0);
  for (int k = 0; k < 3; ++k) {
    progressive.renderNext(s.scene, s.tf, s.camera, s.settings);
    RenderSettings frameSettings = s.settings;
    frameSettings.seed = s.settings.seed + k;
    const Image frame = single.render(s.scene, s.tf, s.camera, frameSettings).image;
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += frame.pixels[i].r;
  }
  EXPECT_EQ(progressive.frameCount(), 3);
  for (std::size_t i = 0; i < sum.size(); ++i)
    ASSERT_FLOAT_EQ(progressive.average().pixels[i].r, static_cast<float>(sum[i] / 3.0)) << i;
}

TEST(Progressive, ChangesRestartAndSeedOrThreadsDoNot) {
  SpxSetup s;
  ProgressiveRenderer progressive(BackendKind::Cpu);
  progressive.renderNext(s.scene, s.tf, s.camera, s.settings);
  RenderSettings other = s.settings;
  other.seed = 99;
  other.threads = 1;
  progressive.renderNext(s.scene, s.tf, s.camera, other);
  EXPECT_EQ(progressive.frameCount(), 2);

  Camera moved = s.camera;
  moved.eye[0] += 0.01;
  progressive.renderNext(s.scene, s.tf, moved, s.settings);
  EXPECT_EQ(progressive.frameCount(), 1);
  progressive.renderNext(s.scene, s.tf, moved, s.settings);

  TransferFunction tf = s.tf;
  tf.setRange(s.scene.scalarMin(), s.scene.scalarMax() * 2.0f);
  progressive.renderNext(s.scene, tf, moved, s.settings);
  EXPECT_EQ(progressive.frameCount(), 1);

  RenderSettings level = s.settings;
  level.subpixelLevel = 2;
  progressive.renderNext(s.scene, tf, moved, level);
  EXPECT_EQ(progressive.frameCount(), 1);

  const Scene sameMesh(test::spxMesh().view(), "density");  // another Scene object
  progressive.renderNext(sameMesh, tf, moved, level);
  EXPECT_EQ(progressive.frameCount(), 1);

  progressive.reset();
  EXPECT_EQ(progressive.frameCount(), 0);
}

TEST(Progressive, AFailedFrameKeepsTheRun) {
  SpxSetup s;
  ProgressiveRenderer progressive(BackendKind::Cpu);
  progressive.renderNext(s.scene, s.tf, s.camera, s.settings);
  const Image before = progressive.average();
  RenderSettings bad = s.settings;
  bad.subpixelLevel = 0;
  EXPECT_THROW(progressive.renderNext(s.scene, s.tf, s.camera, bad), InvalidArgumentError);
  EXPECT_EQ(progressive.frameCount(), 1);
  EXPECT_EQ(progressive.average().pixels, before.pixels);
}

}  // namespace
}  // namespace pbvr
