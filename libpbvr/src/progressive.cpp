#include "pbvr/progressive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "allocation_failure.hpp"
#include "huge_pages.hpp"
#include "pbvr/error.hpp"
#include "running_mean.hpp"

namespace pbvr {

ProgressiveRenderer::ProgressiveRenderer(BackendKind kind) : renderer_(kind) {}

void ProgressiveRenderer::reset() {
  frames_ = 0;
  regionFrames_ = 0;
  blockFrames_.clear();
}

bool ProgressiveRenderer::sameInputs(const Scene& scene, const TransferFunction& tf,
                                     const Camera& camera, const RenderSettings& settings) const {
  RenderSettings comparable = settings;
  comparable.seed = settings_.seed;
  comparable.threads = settings_.threads;
  return frames_ > 0 && scene.id() == sceneId_ && tf.rangeMin() == tfMin_ &&
         tf.rangeMax() == tfMax_ && tf.table() == tfTable_ && camera == camera_ &&
         comparable == settings_;
}

const Image& ProgressiveRenderer::renderNext(const Scene& scene, const TransferFunction& tf,
                                             const Camera& camera, const RenderSettings& settings) {
  const bool restart = !sameInputs(scene, tf, camera, settings);
  RenderSettings frameSettings = restart ? settings : settings_;
  frameSettings.threads = settings.threads;
  frameSettings.seed = (restart ? settings.seed : settings_.seed) +
                       static_cast<std::uint64_t>(restart ? 0 : frameCount());
  // Render first: if it throws, the run so far stays as it was.
  renderer_.render(scene, tf, camera, frameSettings, frame_);

  const std::size_t pixels = frame_.image.pixels.size();
  if (restart) {
    // Room for the new run first: when it cannot be had, the run so far stays
    // as it was. No zero fill: the first frame's loop writes every sum.
    if (4 * pixels > sum_.capacity() || 3 * pixels > m2_.capacity() ||
        pixels > average_.pixels.capacity()) {
      detail::convertAllocationFailure(
          "the running mean and variance of the " + std::to_string(frame_.image.width) + "x" +
              std::to_string(frame_.image.height) + " image (" +
              std::to_string((pixels * (7 * sizeof(double) + sizeof(Rgba))) >> 20) + " MiB)",
          [&] {
            std::vector<double> sum, m2;
            std::vector<Rgba> average;
            detail::resizeRewritten(sum, 4 * pixels);
            detail::resizeRewritten(m2, 3 * pixels);
            detail::resizeRewritten(average, pixels);
            sum_.swap(sum);
            m2_.swap(m2);
            average_.pixels.swap(average);
          });
    }
    frames_ = 0;
    regionFrames_ = 0;
    blockFrames_.clear();
    detail::resizeRewritten(sum_, 4 * pixels);
    detail::resizeRewritten(m2_, 3 * pixels);
    average_.width = frame_.image.width;
    average_.height = frame_.image.height;
    detail::resizeRewritten(average_.pixels, pixels);
    sceneId_ = scene.id();
    tfTable_ = tf.table();
    tfMin_ = tf.rangeMin();
    tfMax_ = tf.rangeMax();
    camera_ = camera;
    settings_ = settings;
  }
  ++frames_;
  if (blockFrames_.empty()) {
    m2Total_ = detail::addToRunningMean(frame_.image, frames_, sum_, m2_, &average_);
  } else {
    // A run that rendered regions: its pixels have frames of their own.
    addToBlocks({0, 0, average_.width, average_.height}, {0, 0, blocksX_, blocksY_});
    sinceWholeFrame_ = 0;
  }
  frame_.stats.framesAccumulated = frameCount();
  frame_.stats.regionFrames = regionFrames_;
  frame_.stats.estimatedRmse = estimatedRmse();
  return average_;
}

double ProgressiveRenderer::estimatedRmse() const {
  if (frames_ < 2 || average_.pixels.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (!blockFrames_.empty()) {
    double meanVariance = 0.0;  // summed over pixels and R, G, B, then divided
    for (std::size_t b = 0; b < blockFrames_.size(); ++b)
      meanVariance += blockVariance_[b] / blockFrames_[b];
    meanVariance /= 3.0 * static_cast<double>(average_.pixels.size());
    return std::sqrt(std::max(meanVariance, 0.0));
  }
  // Per pixel and channel: variance m2 / (n - 1), the mean's variance / n.
  const double n = frames_;
  const double meanVariance = m2Total_ / ((n - 1.0) * n * 3.0 * average_.pixels.size());
  return std::sqrt(std::max(meanVariance, 0.0));
}

const char* stopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::TargetError:
      return "target_error";
    case StopReason::TimeBudget:
      return "time_budget";
    case StopReason::Frames:
      return "frames";
  }
  return "frames";
}

void StopRule::validate() const {
  if (!std::isfinite(targetRmse) || targetRmse < 0.0)
    throw InvalidArgumentError("the target error must be finite and >= 0");
  if (!std::isfinite(timeBudgetMs) || timeBudgetMs < 0.0)
    throw InvalidArgumentError("the time budget must be finite and >= 0 ms");
  if (maxFrames < 1) throw InvalidArgumentError("the frame limit must be >= 1");
}

int StopRule::firstCheckedFrame() const {
  return std::clamp(minFrames, 2, maxFrames < 2 ? 2 : maxFrames);
}

const Image& ProgressiveRenderer::renderUntil(const Scene& scene, const TransferFunction& tf,
                                              const Camera& camera, const RenderSettings& settings,
                                              const StopRule& rule, StopReason* reason) {
  rule.validate();
  const int minFrames = rule.firstCheckedFrame();
  const auto start = std::chrono::steady_clock::now();
  StopReason stopped = StopReason::Frames;
  int rendered = 0;
  for (;;) {
    if (rule.adaptive && frames_ >= minFrames && sameInputs(scene, tf, camera, settings))
      renderAdaptive(scene, tf, camera, settings);
    else
      renderNext(scene, tf, camera, settings);
    ++rendered;
    if (rendered >= rule.maxFrames) break;
    if (rule.targetRmse > 0.0 && frames_ >= minFrames && estimatedRmse() < rule.targetRmse) {
      stopped = StopReason::TargetError;
      break;
    }
    // The time rule from 2 frames on (an estimate exists): stop before a
    // frame that would, at the mean frame time so far, end past the budget.
    const double elapsed =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (rule.timeBudgetMs > 0.0 && frames_ >= 2 &&
        elapsed + elapsed / rendered > rule.timeBudgetMs) {
      stopped = StopReason::TimeBudget;
      break;
    }
  }
  if (rendered >= rule.maxFrames && rule.targetRmse > 0.0 && estimatedRmse() < rule.targetRmse)
    stopped = StopReason::TargetError;
  if (reason != nullptr) *reason = stopped;
  return average_;
}

}  // namespace pbvr
