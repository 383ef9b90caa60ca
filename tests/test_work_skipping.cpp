// Work a scene does not need is skipped, and the image does not change:
// budgets kept across camera moves, cells outside the view or transparent
// under the TF drawing no candidates, and the image left on the device.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/backends.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

bool identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgba)) == 0;
}

struct SpxView : test::SpxRainbow {
  RenderSettings settings;
  SpxView() : SpxRainbow(0.6f) {
    settings.width = 96;
    settings.height = 72;
    settings.particleBudget = 300'000;
  }
  Camera camera(double azimuth) const {
    return Camera::frame(scene.bounds(), 96.0 / 72.0, azimuth, 20.0);
  }
  /// The TF with the lowest 90% of its range transparent: few tiles hold
  /// particles.
  TransferFunction mostlyTransparentTf() const {
    std::vector<Rgba> table = tf.table();
    for (std::size_t k = 0; k < table.size() * 9 / 10; ++k) table[k].a = 0.0f;
    TransferFunction sparse(table, 0.0f, 1.0f);
    sparse.setRange(scene.scalarMin(), scene.scalarMax());
    return sparse;
  }
};

using WorkSkipping = test::BackendTest;

TEST_P(WorkSkipping, PaperModeCameraMovesReuseTheBudget) {
  SpxView s;
  Renderer renderer(GetParam());
  Frame frame = renderer.render(s.scene, s.tf, s.camera(30.0), s.settings);
  EXPECT_FALSE(frame.stats.budgetReused);
  renderer.render(s.scene, s.tf, s.camera(75.0), s.settings, frame);
  EXPECT_TRUE(frame.stats.budgetReused);
  // The same image as a renderer that computed everything afresh.
  Renderer fresh(GetParam());
  const Frame expected = fresh.render(s.scene, s.tf, s.camera(75.0), s.settings);
  EXPECT_FALSE(expected.stats.budgetReused);
  EXPECT_TRUE(identical(frame.image, expected.image));
  EXPECT_EQ(frame.stats.particlesGenerated, expected.stats.particlesGenerated);
  EXPECT_EQ(frame.stats.particlesEmitted, expected.stats.particlesEmitted);

  // A new seed, TF or budget is a new budget.
  s.settings.seed = 2;
  renderer.render(s.scene, s.tf, s.camera(75.0), s.settings, frame);
  EXPECT_FALSE(frame.stats.budgetReused);
  s.tf = TransferFunction::preset("rainbow", 0.5f);
  s.tf.setRange(s.scene.scalarMin(), s.scene.scalarMax());
  renderer.render(s.scene, s.tf, s.camera(75.0), s.settings, frame);
  EXPECT_FALSE(frame.stats.budgetReused);
  s.settings.particleBudget = 200'000;
  renderer.render(s.scene, s.tf, s.camera(75.0), s.settings, frame);
  EXPECT_FALSE(frame.stats.budgetReused);
}

TEST_P(WorkSkipping, OpacityModeRebuildsTheBudgetWhenTheCameraMoves) {
  // Its density depends on the view (A_sub(z) cos(theta)).
  SpxView s;
  s.settings.density = DensityModel::OpacityCorrect;
  s.settings.unitDistance = 0.3;
  Renderer renderer(GetParam());
  Frame frame = renderer.render(s.scene, s.tf, s.camera(30.0), s.settings);
  renderer.render(s.scene, s.tf, s.camera(30.0), s.settings, frame);
  EXPECT_TRUE(frame.stats.budgetReused);
  renderer.render(s.scene, s.tf, s.camera(75.0), s.settings, frame);
  EXPECT_FALSE(frame.stats.budgetReused);
}

TEST_P(WorkSkipping, CellsOutsideTheViewDrawNoCandidates) {
  SpxView s;
  Renderer renderer(GetParam());
  // Close in on the centre: much of the mesh is outside the view.
  Camera close = s.camera(30.0);
  close.fovYDegrees = 8.0;
  const Frame frame = renderer.render(s.scene, s.tf, close, s.settings);
  EXPECT_GT(frame.stats.particlesCulled, frame.stats.particlesGenerated / 10);
  EXPECT_LT(frame.stats.particlesCulled, frame.stats.particlesGenerated);
  EXPECT_GT(frame.stats.particlesProjected, 0u);
  // Looking away from the mesh, every candidate is culled.
  Camera away = close;
  for (int k = 0; k < 3; ++k) away.target[k] = 2.0 * close.eye[k] - close.target[k];
  const Frame empty = renderer.render(s.scene, s.tf, away, s.settings);
  EXPECT_EQ(empty.stats.particlesCulled, empty.stats.particlesGenerated);
  EXPECT_EQ(empty.stats.particlesEmitted, 0u);
}

TEST_P(WorkSkipping, ATfTransparentOver90PercentDrawsAboutATenthOfTheCandidates) {
  // A uniform box with the scalar x: a TF opaque only over the top tenth of
  // the range leaves candidates only in the cells that reach it.
  const TetMesh mesh = test::xRampBox(20);
  const Scene scene(mesh.view(), "x");
  TransferFunction opaque({{1, 1, 1, 0.5f}, {1, 1, 1, 0.5f}}, scene.scalarMin(), scene.scalarMax());
  std::vector<Rgba> table(100, Rgba{1, 1, 1, 0.0f});
  for (int k = 90; k < 100; ++k) table[k].a = 0.5f;
  const TransferFunction tenth(table, scene.scalarMin(), scene.scalarMax());
  RenderSettings settings;
  settings.width = settings.height = 64;
  settings.particleBudget = 400'000;
  const Camera camera = Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  Renderer renderer(GetParam());
  const Frame full = renderer.render(scene, opaque, camera, settings);
  const Frame sparse = renderer.render(scene, tenth, camera, settings);
  const double ratio = sparse.stats.expectedCandidates / full.stats.expectedCandidates;
  // A tenth of the volume, and the layer of cells below the step reaches
  // into the TF's ramp up to it (to a tenth of the opacity): 0.105.
  EXPECT_NEAR(ratio, 0.105, 0.005);
  EXPECT_NEAR(static_cast<double>(sparse.stats.particlesGenerated), sparse.stats.expectedCandidates,
              5.0 * std::sqrt(sparse.stats.expectedCandidates));
}

TEST_P(WorkSkipping, DeviceImageEqualsTheHostImage) {
  SpxView s;
  Renderer renderer(GetParam());
  const Frame host = renderer.render(s.scene, s.tf, s.camera(30.0), s.settings);
  s.settings.imageMemory = ImageMemory::Device;
  const Frame device = renderer.render(s.scene, s.tf, s.camera(30.0), s.settings);
  if (GetParam() == BackendKind::Cuda) {
    ASSERT_NE(device.devicePixels, nullptr);
    EXPECT_TRUE(device.image.pixels.empty());
    EXPECT_EQ(device.stats.stage("host_copy"), 0.0);
  } else {
    EXPECT_EQ(device.devicePixels, nullptr);  // the CPU backend's memory is the host's
  }
  EXPECT_TRUE(identical(hostImage(device), host.image));
}

// The CUDA backend empties the subpixels as it superimposes them instead of
// clearing the buffer before each frame; a shrinking, growing or failed
// frame must still start from an empty buffer.
TEST_P(WorkSkipping, EachFrameStartsFromAnEmptySubpixelBuffer) {
  SpxView s;
  Renderer renderer(GetParam());
  Frame frame;
  auto expectFresh = [&](int width, int level) {
    s.settings.width = width;
    s.settings.subpixelLevel = level;
    renderer.render(s.scene, s.tf, s.camera(30.0), s.settings, frame);
    Renderer fresh(GetParam());
    const Frame expected = fresh.render(s.scene, s.tf, s.camera(30.0), s.settings);
    EXPECT_TRUE(identical(frame.image, expected.image)) << width << " px, level " << level;
  };
  expectFresh(96, 3);
  expectFresh(96, 3);  // the buffer the previous frame emptied
  expectFresh(64, 2);  // a smaller one inside it
  expectFresh(96, 4);  // larger than any before
  expectFresh(96, 3);
  s.settings.subpixelLevel = 0;  // invalid: refused before any work
  EXPECT_THROW(renderer.render(s.scene, s.tf, s.camera(30.0), s.settings, frame),
               InvalidArgumentError);
  expectFresh(96, 3);
}

// What a backend keeps from frame to frame (bounds, live cells and their
// means, counts; on CUDA the subpixels superimpose left empty, and the
// screen tiles no particle reached, which it neither reads nor empties) must
// give every frame the image and totals a fresh renderer gives it: across new
// seeds, a TF that leaves most tiles empty and back, and budget changes.
TEST_P(WorkSkipping, KeptBudgetsAndEmptyTilesGiveTheImagesOfAFreshRenderer) {
  SpxView s;
  const TransferFunction sparse = s.mostlyTransparentTf();
  const TransferFunction full = s.tf;
  Renderer renderer(GetParam());
  Frame frame;
  int step = 0;
  auto expectFresh = [&](const TransferFunction& tf) {
    renderer.render(s.scene, tf, s.camera(30.0), s.settings, frame);
    Renderer fresh(GetParam());
    const Frame expected = fresh.render(s.scene, tf, s.camera(30.0), s.settings);
    EXPECT_TRUE(identical(frame.image, expected.image)) << "frame " << step;
    EXPECT_EQ(frame.stats.particlesGenerated, expected.stats.particlesGenerated) << step;
    EXPECT_EQ(frame.stats.particlesProjected, expected.stats.particlesProjected) << step;
    ++step;
  };
  for (const DensityModel density : {DensityModel::Paper, DensityModel::OpacityCorrect}) {
    s.settings.density = density;
    s.settings.unitDistance = 0.3;
    s.settings.particleBudget = 300'000;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {  // the means kept, new counts
      s.settings.seed = seed;
      expectFresh(full);
    }
    expectFresh(sparse);  // few tiles hold particles
    s.settings.seed = 4;
    expectFresh(sparse);
    expectFresh(full);                   // every tile again, after frames that left most untouched
    s.settings.particleBudget = 30'000;  // opacity-correct mode: means scaled anew
    expectFresh(full);
    s.settings.seed = 5;
    expectFresh(full);
  }
  // The sparse TF does leave most of the image empty.
  renderer.render(s.scene, sparse, s.camera(30.0), s.settings, frame);
  int covered = 0;
  for (const Rgba& pixel : frame.image.pixels) covered += pixel.a > 0.0f;
  EXPECT_GT(covered, 0);
  EXPECT_LT(covered, static_cast<int>(frame.image.pixels.size()) / 2);
}

// On CUDA, a pixel that no particle reached in this frame or the one before
// is not written again. Whatever changes what an empty pixel holds or where
// it lies (background, level, image size, the Gaussian's buffer) or which
// pixels were empty (the camera) must write it anew: each frame is the
// image a fresh renderer gives.
TEST_P(WorkSkipping, EmptyPixelsKeptFromTheLastFrameAreThoseOfAFreshRenderer) {
  SpxView s;
  const TransferFunction sparse = s.mostlyTransparentTf();
  Renderer renderer(GetParam());
  Frame frame;
  double azimuth = 30.0;
  int step = 0;
  auto expectFresh = [&](const TransferFunction& tf) {
    renderer.render(s.scene, tf, s.camera(azimuth), s.settings, frame);
    Renderer fresh(GetParam());
    const Frame expected = fresh.render(s.scene, tf, s.camera(azimuth), s.settings);
    EXPECT_TRUE(identical(frame.image, expected.image)) << "frame " << step;
    ++step;
  };
  expectFresh(sparse);
  ++s.settings.seed;
  expectFresh(sparse);  // empty in both frames: kept
  azimuth = 120.0;
  expectFresh(sparse);  // the object moved: pixels it left are emptied
  s.settings.background = {0.2f, 0.3f, 0.4f, 1.0f};
  expectFresh(sparse);
  s.settings.gaussian = true;
  expectFresh(sparse);
  ++s.settings.seed;
  expectFresh(sparse);
  s.settings.gaussian = false;
  expectFresh(sparse);
  s.settings.subpixelLevel = 2;
  expectFresh(sparse);
  s.settings.width = 80;
  expectFresh(sparse);
  expectFresh(s.tf);  // every pixel reached, then few again
  expectFresh(sparse);
}

PBVR_INSTANTIATE_FOR_BACKENDS(WorkSkipping);

}  // namespace
}  // namespace pbvr
