// pbvr: progressive frames over ranks, each frame's keys composited, the
// frames averaged per pixel as ProgressiveRenderer averages them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mpi_call.hpp"
#include "pbvr/error.hpp"
#include "pbvr/mpi.hpp"
#include "running_mean.hpp"

namespace pbvr::mpi {

const Image& DistributedRenderer::renderProgressive(const Scene& scene, const TransferFunction& tf,
                                                    const Camera& camera,
                                                    const RenderSettings& settings,
                                                    const DisplayLayout& layout, int frames,
                                                    Compositing compositing) {
  if (frames < 1) throw InvalidArgumentError("a progressive run needs at least one frame");
  return renderUntil(scene, tf, camera, settings, layout, StopRule{.maxFrames = frames}, nullptr,
                     compositing);
}

const Image& DistributedRenderer::renderUntil(const Scene& scene, const TransferFunction& tf,
                                              const Camera& camera, const RenderSettings& settings,
                                              const DisplayLayout& layout, const StopRule& rule,
                                              StopReason* reason, Compositing compositing) {
  rule.validate();
  // Ranks composite whole frames (or the layout's regions) of one frame index.
  if (rule.adaptive)
    throw InvalidArgumentError(
        "StopRule::adaptive is for one process's image, not DistributedRenderer");
  const int minFrames = rule.firstCheckedFrame();
  const auto start = std::chrono::steady_clock::now();
  stats_ = CompositeStats{};
  StopReason stopped = StopReason::Frames;
  double rmse = std::numeric_limits<double>::quiet_NaN();
  int frames = 0;
  for (;;) {
    RenderSettings frameSettings = settings;
    frameSettings.seed = settings.seed + static_cast<std::uint64_t>(frames);
    frame(scene, tf, camera, frameSettings, layout, compositing, stats_);
    ++frames;
    // The per-pixel sums and Welford's squared deviations, by the function
    // ProgressiveRenderer uses, so that the mean has its bits.
    const std::size_t pixels = image_.pixels.size();
    if (frames == 1) {
      sum_.assign(4 * pixels, 0.0);
      m2_.assign(3 * pixels, 0.0);
    }
    // [0]: this rank's sum of squared deviations, [1]: its pixels.
    double totals[2] = {pbvr::detail::addToRunningMean(image_, frames, sum_, m2_, nullptr),
                        static_cast<double>(pixels)};
    // One reduction a frame gives every rank the same estimate and clock.
    const double elapsed =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    double sums[2] = {0.0, 0.0}, slowest = 0.0;
    detail::check(MPI_Allreduce(totals, sums, 2, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
    detail::check(MPI_Allreduce(&elapsed, &slowest, 1, MPI_DOUBLE, MPI_MAX, comm_),
                  "MPI_Allreduce");
    if (frames >= 2 && sums[1] > 0.0) {
      const double n = frames;
      rmse = std::sqrt(std::max(sums[0] / ((n - 1.0) * n * 3.0 * sums[1]), 0.0));
    }
    if (frames >= rule.maxFrames) break;
    if (rule.targetRmse > 0.0 && frames >= minFrames && rmse < rule.targetRmse) {
      stopped = StopReason::TargetError;
      break;
    }
    if (rule.timeBudgetMs > 0.0 && frames >= 2 && slowest + slowest / frames > rule.timeBudgetMs) {
      stopped = StopReason::TimeBudget;
      break;
    }
  }
  if (frames >= rule.maxFrames && rule.targetRmse > 0.0 && rmse < rule.targetRmse)
    stopped = StopReason::TargetError;
  const double inverse = 1.0 / frames;
  for (std::size_t i = 0; i < image_.pixels.size(); ++i)
    image_.pixels[i] = {static_cast<float>(sum_[4 * i] * inverse),
                        static_cast<float>(sum_[4 * i + 1] * inverse),
                        static_cast<float>(sum_[4 * i + 2] * inverse),
                        static_cast<float>(sum_[4 * i + 3] * inverse)};
  stats_.frame.framesAccumulated = frames;
  stats_.frame.estimatedRmse = rmse;
  stats_.frame.stoppedBy = stopReasonName(stopped);
  if (reason != nullptr) *reason = stopped;
  return image_;
}

}  // namespace pbvr::mpi
