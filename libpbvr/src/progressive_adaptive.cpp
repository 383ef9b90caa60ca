// pbvr: StopRule::adaptive, frames spent where the error is.
//
// The image is cut into blocks; every block's pixels share a frame count and
// keep their own running mean and variance. After the run's first whole
// frames, each frame renders the rectangle of blocks that removes the most
// estimated variance per millisecond, through RenderSettings::region, whose
// pixels are those of a whole frame bit for bit (tests/test_region.cpp). Each
// pixel's frames are independent frames of the same inputs, so its mean has
// the same expectation whichever frames it got (docs/adaptive.md).
#include <algorithm>
#include <cmath>
#include <vector>

#include "pbvr/progressive.hpp"
#include "running_mean.hpp"

namespace pbvr {

namespace {

// At least every this many frames the whole image, so that no block's
// variance estimate rests on its first frames alone.
constexpr int kWholeFrameEvery = 8;
// The grid of blocks: at most this many along the image's longer side.
constexpr int kBlocksAcross = 16;

// Optical depth of a pixel of the mean: where the frame's candidates land
// in opacity mode (alpha = 1 - exp(-tau)), capped where alpha saturates.
double opticalDepth(float alpha) {
  return -std::log1p(-std::min(static_cast<double>(alpha), 0.999));
}

// Sums over rectangles of a blocksX x blocksY grid: table (blocksX + 1) x
// (blocksY + 1), entry (x, y) the sum of the blocks left of x and above y.
std::vector<double> prefixSums(const std::vector<double>& value, int blocksX, int blocksY) {
  std::vector<double> table(static_cast<std::size_t>(blocksX + 1) * (blocksY + 1), 0.0);
  const int stride = blocksX + 1;
  for (int y = 0; y < blocksY; ++y)
    for (int x = 0; x < blocksX; ++x)
      table[(y + 1) * stride + x + 1] = value[y * blocksX + x] + table[y * stride + x + 1] +
                                        table[(y + 1) * stride + x] - table[y * stride + x];
  return table;
}

double rectangleSum(const std::vector<double>& table, int stride, int x0, int y0, int x1, int y1) {
  return table[y1 * stride + x1] - table[y0 * stride + x1] - table[y1 * stride + x0] +
         table[y0 * stride + x0];
}

}  // namespace

void ProgressiveRenderer::startBlocks() {
  const int width = average_.width, height = average_.height;
  blockSize_ = std::max(16, (std::max(width, height) + kBlocksAcross - 1) / kBlocksAcross);
  blocksX_ = (width + blockSize_ - 1) / blockSize_;
  blocksY_ = (height + blockSize_ - 1) / blockSize_;
  const std::size_t blocks = static_cast<std::size_t>(blocksX_) * blocksY_;
  blockFrames_.assign(blocks, frames_);
  blockVariance_.assign(blocks, 0.0);
  std::vector<double> depth(blocks, 0.0), area(blocks, 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      const std::size_t b = static_cast<std::size_t>(y / blockSize_) * blocksX_ + x / blockSize_;
      const double* d = &m2_[3 * i];
      blockVariance_[b] += (d[0] + d[1] + d[2]) / (frames_ - 1);
      depth[b] += opticalDepth(average_.pixels[i].a);
      area[b] += 1.0;
    }
  // The last whole frame's cost, split: candidates are generated where the
  // optical depth is (the cells that cannot reach a region draw nothing),
  // resolving and smoothing cost by the pixel; the rest (classification,
  // the budget's pass over the cells, the frame's set-up) every frame pays.
  const FrameStats& stats = frame_.stats;
  const double total = std::max(stats.totalMs, 1e-6);
  const double generate = std::min(stats.stage("generate"), total);
  const double perPixel =
      std::min(stats.stage("resolve") + stats.stage("gaussian"), total - generate);
  fixedCostMs_ = total - generate - perPixel;
  double depthTotal = 0.0;
  for (double t : depth) depthTotal += t;
  const double pixels = static_cast<double>(width) * height;
  blockCost_.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    // An empty image spreads the generation by area.
    const double depthShare = depthTotal > 0.0 ? depth[b] / depthTotal : area[b] / pixels;
    blockCost_[b] = generate * depthShare + perPixel * area[b] / pixels;
  }
  sinceWholeFrame_ = 0;
}

void ProgressiveRenderer::addToBlocks(const PixelRect& rendered, const PixelRect& blocks) {
  const int width = average_.width, height = average_.height;
  for (int by = blocks.y; by < blocks.y + blocks.height; ++by)
    for (int bx = blocks.x; bx < blocks.x + blocks.width; ++bx) {
      const std::size_t b = static_cast<std::size_t>(by) * blocksX_ + bx;
      const int n = ++blockFrames_[b];
      double variance = 0.0;
      const int yEnd = std::min(height, (by + 1) * blockSize_);
      const int xEnd = std::min(width, (bx + 1) * blockSize_);
      for (int y = by * blockSize_; y < yEnd; ++y)
        for (int x = bx * blockSize_; x < xEnd; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * width + x;
          const Rgba& p =
              frame_.image.pixels[static_cast<std::size_t>(y - rendered.y) * rendered.width +
                                  (x - rendered.x)];
          average_.pixels[i] = detail::addPixelToRunningMean(p, n, &sum_[4 * i], &m2_[3 * i]);
          const double* d = &m2_[3 * i];
          variance += d[0] + d[1] + d[2];
        }
      blockVariance_[b] = variance / (n - 1);
    }
}

void ProgressiveRenderer::renderAdaptive(const Scene& scene, const TransferFunction& tf,
                                         const Camera& camera, const RenderSettings& settings) {
  if (blockFrames_.empty()) {
    // Not within a region of the user's own.
    if (settings_.region.width != 0) {
      renderNext(scene, tf, camera, settings);
      return;
    }
    startBlocks();
  }
  if (++sinceWholeFrame_ >= kWholeFrameEvery) {
    renderNext(scene, tf, camera, settings);
    return;
  }
  // A frame of block b removes variance V_b / n_b - V_b / (n_b + 1) from the
  // sum whose mean estimatedRmse() reports; the rectangle with the most of it
  // per millisecond, the whole image among them.
  const std::size_t blocks = blockFrames_.size();
  std::vector<double> gain(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const double n = blockFrames_[b];
    gain[b] = blockVariance_[b] / (n * (n + 1.0));
  }
  const std::vector<double> gains = prefixSums(gain, blocksX_, blocksY_);
  const std::vector<double> costs = prefixSums(blockCost_, blocksX_, blocksY_);
  const int stride = blocksX_ + 1;
  PixelRect best{0, 0, blocksX_, blocksY_};
  double bestRate = rectangleSum(gains, stride, 0, 0, blocksX_, blocksY_) /
                    (fixedCostMs_ + rectangleSum(costs, stride, 0, 0, blocksX_, blocksY_));
  for (int y0 = 0; y0 < blocksY_; ++y0)
    for (int y1 = y0 + 1; y1 <= blocksY_; ++y1)
      for (int x0 = 0; x0 < blocksX_; ++x0)
        for (int x1 = x0 + 1; x1 <= blocksX_; ++x1) {
          const double rate = rectangleSum(gains, stride, x0, y0, x1, y1) /
                              (fixedCostMs_ + rectangleSum(costs, stride, x0, y0, x1, y1));
          if (rate > bestRate) {
            bestRate = rate;
            best = {x0, y0, x1 - x0, y1 - y0};
          }
        }
  if (best.width == blocksX_ && best.height == blocksY_) {
    renderNext(scene, tf, camera, settings);
    return;
  }
  // The blocks' pixels, and around them the Gaussian's one-pixel margin.
  const int margin = settings_.gaussian ? 1 : 0;
  const int x0 = best.x * blockSize_, y0 = best.y * blockSize_;
  const int x1 = std::min(average_.width, (best.x + best.width) * blockSize_);
  const int y1 = std::min(average_.height, (best.y + best.height) * blockSize_);
  const int rx0 = std::max(0, x0 - margin), ry0 = std::max(0, y0 - margin);
  const int rx1 = std::min(average_.width, x1 + margin);
  const int ry1 = std::min(average_.height, y1 + margin);
  RenderSettings regionSettings = settings_;
  regionSettings.threads = settings.threads;
  regionSettings.seed = settings_.seed + static_cast<std::uint64_t>(frameCount());
  regionSettings.region = {rx0, ry0, rx1 - rx0, ry1 - ry0};
  renderer_.render(scene, tf, camera, regionSettings, frame_);
  addToBlocks(regionSettings.region, best);
  ++regionFrames_;
  frame_.stats.framesAccumulated = frameCount();
  frame_.stats.regionFrames = regionFrames_;
  frame_.stats.estimatedRmse = estimatedRmse();
}

}  // namespace pbvr
