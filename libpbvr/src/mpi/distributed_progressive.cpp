// pbvr: progressive frames over ranks, each frame's keys composited, the
// frames averaged per pixel as ProgressiveRenderer averages them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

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
  if (!std::isfinite(rule.targetRmse) || rule.targetRmse < 0.0)
    throw InvalidArgumentError("the target error must be finite and >= 0");
  if (!std::isfinite(rule.timeBudgetMs) || rule.timeBudgetMs < 0.0)
    throw InvalidArgumentError("the time budget must be finite and >= 0 ms");
  if (rule.maxFrames < 1) throw InvalidArgumentError("the frame limit must be >= 1");
  const int minFrames = std::clamp(rule.minFrames, 2, rule.maxFrames < 2 ? 2 : rule.maxFrames);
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
    // The per-pixel sums and Welford's squared deviations exactly as
    // ProgressiveRenderer::renderNext updates them (src/progressive.cpp), so
    // that the mean has its bits.
    const std::size_t pixels = image_.pixels.size();
    if (frames == 1) {
      sum_.assign(4 * pixels, 0.0);
      m2_.assign(3 * pixels, 0.0);
    }
    const bool first = frames == 1;
    const double inverse = 1.0 / frames;
    const double previous = first ? 0.0 : 1.0 / (frames - 1);
    // [0]: this rank's sum of squared deviations, [1]: its pixels.
    double totals[2] = {0.0, static_cast<double>(pixels)};
    for (std::size_t i = 0; i < pixels; ++i) {
      const Rgba& p = image_.pixels[i];
      double* s = &sum_[4 * i];
      double* m2 = &m2_[3 * i];
      const double value[4] = {p.r, p.g, p.b, p.a};
      for (int k = 0; k < 3; ++k) {
        const double before = first ? value[k] : value[k] - s[k] * previous;
        const double after = value[k] - ((first ? 0.0 : s[k]) + value[k]) * inverse;
        m2[k] = first ? 0.0 : m2[k] + before * after;
        totals[0] += m2[k];
      }
      for (int k = 0; k < 4; ++k) s[k] = (first ? 0.0 : s[k]) + value[k];
    }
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
