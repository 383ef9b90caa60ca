// Progressive frames after 10,000 frames (issue 21): the mean image and the
// error estimate stay those of the double-precision mean of the same frames
// (docs/architecture.md, decision 9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "pbvr/progressive.hpp"
#include "pbvr/renderer.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

// An 8x8 image at l = 2 of a 48-tet box, 3000 candidates a frame: 10,000
// frames take about a second. The same frames are rendered one by one
// (seeds seed + k, as the progressive run draws them) and summed here in
// double, with each pixel's squared deviations taken in a second pass.
//
// Error bound of the mean: the double sum of 10^4 values in [0, 1] is below
// 2^14, where a double's ulp is 2^-39, so the sums agree to 10^4 * 2^-39 =
// 2e-8 whatever the order; the mean's conversion to float rounds by half a
// float ulp (2^-25 near 1). So the progressive mean is within 2^-23 = 1.2e-7
// of the double mean. (A float running sum would not be: at 5000 its ulp is
// 2^-11, and 10^4 roundings of up to 2^-12 leave errors near 1e-6 in the mean.)
// Error bound of the estimate: Welford's update is backward stable, so its
// sum of squared deviations matches the two-pass sum to about n * 2^-53
// relative: 1e-9 relative is far above that.
TEST(NumericsProgressive, TenThousandFramesKeepTheDoubleMeanAndTheVariance) {
  const TetMesh mesh = test::xRampBox(2);
  const Scene scene(mesh.view(), "x");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.7f);
  tf.setRange(-1.0f, 1.0f);
  const Camera camera = Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  RenderSettings settings;
  settings.width = settings.height = 8;
  settings.subpixelLevel = 2;
  settings.particleBudget = 3000;
  settings.seed = 11;
  settings.threads = 1;
  constexpr int kFrames = 10'000;
  constexpr std::size_t kValues = 8 * 8 * 4;

  ProgressiveRenderer progressive(BackendKind::Cpu);
  Renderer single(BackendKind::Cpu);
  RenderSettings one = settings;
  Frame frame;
  std::vector<float> frames(kValues * kFrames);
  std::vector<double> sum(kValues, 0.0);
  for (int k = 0; k < kFrames; ++k) {
    progressive.renderNext(scene, tf, camera, settings);
    one.seed = settings.seed + static_cast<std::uint64_t>(k);
    single.render(scene, tf, camera, one, frame);
    for (std::size_t p = 0; p < 64; ++p) {
      const Rgba& c = frame.image.pixels[p];
      const float v[4] = {c.r, c.g, c.b, c.a};
      for (int ch = 0; ch < 4; ++ch) {
        frames[k * kValues + 4 * p + ch] = v[ch];
        sum[4 * p + ch] += v[ch];
      }
    }
  }
  ASSERT_EQ(progressive.frameCount(), kFrames);

  const Image& mean = progressive.average();
  double squaredDeviations = 0.0, largestMean = 0.0;
  for (std::size_t p = 0; p < 64; ++p) {
    const Rgba& c = mean.pixels[p];
    const float got[4] = {c.r, c.g, c.b, c.a};
    for (int ch = 0; ch < 4; ++ch) {
      const double expected = sum[4 * p + ch] / kFrames;
      largestMean = std::max(largestMean, expected);
      ASSERT_NEAR(got[ch], expected, std::ldexp(1.0, -23)) << "pixel " << p << " channel " << ch;
      if (ch == 3) continue;  // the estimate is over R, G and B
      for (int k = 0; k < kFrames; ++k) {
        const double d = frames[k * kValues + 4 * p + ch] - expected;
        squaredDeviations += d * d;
      }
    }
  }
  EXPECT_GT(largestMean, 0.1);  // the frames are not empty
  const double twoPass = std::sqrt(squaredDeviations / ((kFrames - 1.0) * kFrames * 3.0 * 64.0));
  EXPECT_GT(twoPass, 0.0);
  EXPECT_NEAR(progressive.estimatedRmse(), twoPass, 1e-9 * twoPass);
}

}  // namespace
}  // namespace pbvr
