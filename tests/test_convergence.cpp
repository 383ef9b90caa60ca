// Progressive PBVR frames against the exact reference image (issue 4's
// measurements 1-3, on SPX at 40x40).
//
// The reference is the volume rendering integral averaged over each pixel's
// area. A PBVR subpixel is a z-buffer cell: its nearest particle hides the
// rest of its frustum, which is not the same as averaging rays when the
// density varies across the subpixel (at silhouettes). That systematic error
// shrinks with the subpixel's footprint, so the tests bound it relative to
// the single-frame noise instead of expecting zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/image_metrics.hpp"
#include "pbvr/reference.hpp"
#include "pbvr/renderer.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

struct SpxScene : test::SpxRainbow {
  Camera camera;
  RenderSettings settings;
  SpxScene() : SpxRainbow(0.5f) {
    settings.width = settings.height = 40;
    settings.unitDistance = 0.3;  // SPX is about 14 units across
    settings.seed = 3;
    camera = Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  }
  Image reference(const RenderSettings& s) const {
    ReferenceSettings rays;
    rays.raysPerSide = 6;
    return renderReference(scene, tf, camera, s, rays);
  }
};

struct Point {
  double samples;  // frames * l^2
  double rmse;
};

/// F frames with seeds seed..seed+F-1 against the reference: the error of
/// their mean, and how much of it the frame-to-frame noise explains.
struct FrameRun {
  double singleFrameNoise = 0.0;  // RMS over pixels of one frame's standard deviation
  double meanRmse = 0.0;          // RMSE of the F-frame mean
  double meanBias = 0.0;          // mean signed error of the F-frame mean
  double systematic = 0.0;        // sqrt(meanRmse^2 - noise of the mean^2), >= 0
  std::vector<Point> points;      // RMSE of the running mean at F = 1, 2, 4, ...
};

FrameRun measure(const SpxScene& s, const RenderSettings& settings, const Image& reference,
                 int frames) {
  Renderer renderer(BackendKind::Cpu);
  const std::size_t values = 3 * reference.pixels.size();
  std::vector<double> sum(values, 0.0), sumSquares(values, 0.0);
  FrameRun run;
  for (int k = 0; k < frames; ++k) {
    RenderSettings frameSettings = settings;
    frameSettings.seed = settings.seed + static_cast<std::uint64_t>(k);
    const Image image = renderer.render(s.scene, s.tf, s.camera, frameSettings).image;
    for (std::size_t i = 0; i < reference.pixels.size(); ++i) {
      const Rgba& p = image.pixels[i];
      const double c[3] = {p.r, p.g, p.b};
      for (int ch = 0; ch < 3; ++ch) {
        sum[3 * i + ch] += c[ch];
        sumSquares[3 * i + ch] += c[ch] * c[ch];
      }
    }
    const int count = k + 1;
    if ((count & (count - 1)) != 0 && count != frames) continue;
    double squares = 0.0, signedSum = 0.0, variance = 0.0;
    for (std::size_t i = 0; i < reference.pixels.size(); ++i) {
      const Rgba& r = reference.pixels[i];
      const double ref[3] = {r.r, r.g, r.b};
      for (int ch = 0; ch < 3; ++ch) {
        const double mean = sum[3 * i + ch] / count;
        squares += (mean - ref[ch]) * (mean - ref[ch]);
        signedSum += mean - ref[ch];
        if (count > 1) variance += (sumSquares[3 * i + ch] - count * mean * mean) / (count - 1);
      }
    }
    const double rmse = std::sqrt(squares / values);
    if ((count & (count - 1)) == 0) run.points.push_back({double(count), rmse});
    if (count == frames) {
      run.singleFrameNoise = std::sqrt(variance / values);
      run.meanRmse = rmse;
      run.meanBias = signedSum / values;
      const double noiseOfMean = run.singleFrameNoise / std::sqrt(double(frames));
      run.systematic = std::sqrt(std::max(0.0, rmse * rmse - noiseOfMean * noiseOfMean));
    }
  }
  return run;
}

TEST(Convergence, OpacityModeConvergesToTheReferenceAsOneOverSqrtFramesTimesLSquared) {
  SpxScene s;
  s.settings.density = DensityModel::OpacityCorrect;
  s.settings.particleBudget = 1ull << 36;
  const Image reference = s.reference(s.settings);
  std::vector<Point> points;
  for (int level : {1, 2, 4}) {
    SCOPED_TRACE(level);
    RenderSettings settings = s.settings;
    settings.subpixelLevel = level;
    const FrameRun run = measure(s, settings, reference, 32);
    std::printf("level %d noise %.5f rmse32 %.5f systematic %.5f bias %.6f\n", level,
                run.singleFrameNoise, run.meanRmse, run.systematic, run.meanBias);
    EXPECT_LT(run.systematic, 0.1 * run.singleFrameNoise);
    EXPECT_LT(std::abs(run.meanBias), 0.05 * run.singleFrameNoise);
    for (const Point& p : run.points) points.push_back({p.samples * level * level, p.rmse});
  }
  // Least-squares slope of log(rmse) against log(frames * l^2).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Point& p : points) {
    const double x = std::log(p.samples), y = std::log(p.rmse);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double n = static_cast<double>(points.size());
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("slope %.4f\n", slope);
  EXPECT_NEAR(slope, -0.5, 0.1);
}

/// Paper mode's mean image is its reference's: what is left beyond the noise
/// of the mean is small against one frame's noise, and unbiased.
void expectPaperModeMatchesItsReference(const char* label, const FrameRun& run) {
  std::printf("%s noise %.5f rmse32 %.5f systematic %.5f bias %.6f\n", label, run.singleFrameNoise,
              run.meanRmse, run.systematic, run.meanBias);
  EXPECT_LT(run.systematic, 0.1 * run.singleFrameNoise);
  EXPECT_LT(std::abs(run.meanBias), 0.05 * run.singleFrameNoise);
}

TEST(Convergence, PaperModeConvergesToItsOwnReference) {
  SpxScene s;
  s.settings.density = DensityModel::Paper;
  s.settings.subpixelLevel = 4;
  s.settings.particleBudget = 100'000;
  expectPaperModeMatchesItsReference("paper", measure(s, s.settings, s.reference(s.settings), 32));
}

TEST(Convergence, PaperModeWithATfTransparentOver90PercentKeepsItsExpectedImage) {
  // Thinning draws candidates only where the TF can be opaque: on a uniform
  // box whose scalar is x, only in the tenth of the box the TF makes visible.
  // The mean image must still be the reference's.
  const TetMesh mesh = test::xRampBox(12);
  SpxScene s;
  s.scene = Scene(mesh.view(), "x");
  std::vector<Rgba> table(100, Rgba{0.2f, 0.6f, 1.0f, 0.0f});
  for (int k = 90; k < 100; ++k) table[k] = {1.0f, 0.5f, 0.1f, 0.3f};
  s.tf = TransferFunction(table, s.scene.scalarMin(), s.scene.scalarMax());
  s.camera = Camera::frame(s.scene.bounds(), 1.0, 30.0, 20.0);
  s.settings.density = DensityModel::Paper;
  s.settings.subpixelLevel = 4;
  s.settings.particleBudget = 200'000;
  const FrameRun run = measure(s, s.settings, s.reference(s.settings), 32);
  EXPECT_GT(run.singleFrameNoise, 0.01);  // the visible tenth covers much of the image
  expectPaperModeMatchesItsReference("tenth", run);
}

}  // namespace
}  // namespace pbvr
