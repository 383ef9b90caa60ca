// pbvr: progressive frames.
//
// PBVR images are noisy; frames with fresh seeds average towards the expected
// image (docs/architecture.md, decision 9: the error falls as 1/sqrt(frames * l^2)).
// ProgressiveRenderer renders one more frame per call and keeps the running
// mean in double precision. Frame k of a run uses seed `settings.seed + k`
// (the seed at the run's start). Any change of the scene (another Scene
// object), the TF (table or range), the camera or a setting other than the
// seed and the thread count restarts the run.
#pragma once

#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/image.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/stats.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr {

/// When ProgressiveRenderer::renderUntil stops: the first rule met.
struct StopRule {
  /// Stop once the estimated RMSE is below this (0: no such rule), checked
  /// from minFrames frames on (where the estimate is trusted).
  double targetRmse = 0.0;
  /// Stop before a frame that would end past this many milliseconds after
  /// the call's start, at the mean frame time so far (0: no such rule); at
  /// least 2 frames, so that there is an estimate.
  double timeBudgetMs = 0.0;
  /// At most this many frames in this call (>= 1): a run that continues
  /// (nothing changed) adds them to its frames, a restarted one starts anew.
  int maxFrames = 1;
  int minFrames = 4;
  /// Spend frames where the error is: after minFrames whole frames, each
  /// frame renders the rectangle of the image (RenderSettings::region) whose
  /// estimated error falls the most for its expected cost, or the whole
  /// image where no part of it does better, and at least every 8th frame the
  /// whole image; each pixel averages its own frames, so the mean still
  /// converges to the same expected image (docs/adaptive.md, with the time
  /// to an error against whole frames). maxFrames counts every frame.
  bool adaptive = false;

  /// InvalidArgumentError for a negative or non-finite target or budget, or
  /// a frame limit below 1.
  void validate() const;
  /// The frames from which the target error is checked: minFrames within
  /// [2, max(2, maxFrames)].
  int firstCheckedFrame() const;
};

enum class StopReason { TargetError, TimeBudget, Frames };
/// "target_error", "time_budget", "frames".
const char* stopReasonName(StopReason reason);

class ProgressiveRenderer {
 public:
  explicit ProgressiveRenderer(BackendKind kind = BackendKind::Auto);

  /// Renders the next frame and returns the mean of the run so far. Throws as
  /// Renderer::render does; on an error the run so far is kept unchanged.
  const Image& renderNext(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                          const RenderSettings& settings);

  /// Renders frames until `rule` stops it (a changed input restarts the run
  /// first, as renderNext does); returns the mean. Throws InvalidArgumentError
  /// for a negative or non-finite target or budget, or maxFrames < 1.
  const Image& renderUntil(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                           const RenderSettings& settings, const StopRule& rule,
                           StopReason* reason = nullptr);

  /// Frames rendered in the current run (0 after construction or reset()),
  /// those of a region (StopRule::adaptive) included.
  int frameCount() const { return frames_ + regionFrames_; }
  /// The frames of the current run that rendered a region of the image.
  int regionFrameCount() const { return regionFrames_; }
  /// The estimated RMSE of average() against its expected image: the square
  /// root of the mean over pixels and R, G, B of variance / frames, each
  /// pixel's variance over its frames. NaN before 2 frames. What it
  /// does not include: paper mode's model bias against the exact integral,
  /// the Gaussian's blur (it estimates the smoothed image's noise), and the
  /// budget's cap in opacity mode when it binds (FrameStats::densityScale).
  double estimatedRmse() const;
  /// The mean of the run (empty before the first frame).
  const Image& average() const { return average_; }
  /// The statistics of the last frame rendered.
  const FrameStats& lastStats() const { return frame_.stats; }
  /// Starts a new run with the next call.
  void reset();

  Renderer& renderer() { return renderer_; }

 private:
  bool sameInputs(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                  const RenderSettings& settings) const;
  // StopRule::adaptive (progressive_adaptive.cpp).
  void startBlocks();
  void renderAdaptive(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                      const RenderSettings& settings);
  /// Adds frame_ (of `rendered`, in the image's pixels) to the blocks of
  /// `blocks` (in blocks), which it covers.
  void addToBlocks(const PixelRect& rendered, const PixelRect& blocks);

  Renderer renderer_;
  Frame frame_;
  std::vector<double> sum_;  // RGBA per pixel
  std::vector<double> m2_;   // RGB per pixel: sum of squared deviations (Welford)
  Image average_;
  int frames_ = 0;        // whole frames of the run
  int regionFrames_ = 0;  // frames of a region (StopRule::adaptive)
  double m2Total_ = 0.0;  // the sum of m2_, updated with it
  // Once a run renders regions: blocks of blockSize_ x blockSize_ pixels,
  // row-major, each with its frames and the sum of its pixels' variances
  // (m2 / (frames - 1), R, G, B), and each block's cost of a frame as
  // estimated when the regions began (ms).
  int blockSize_ = 0, blocksX_ = 0, blocksY_ = 0;
  std::vector<int> blockFrames_;
  std::vector<double> blockVariance_, blockCost_;
  double fixedCostMs_ = 0.0;  // a frame's cost beyond its blocks'
  int sinceWholeFrame_ = 0;
  // The inputs of the current run.
  std::uint64_t sceneId_ = 0;
  std::vector<Rgba> tfTable_;
  float tfMin_ = 0.0f, tfMax_ = 0.0f;
  Camera camera_;
  RenderSettings settings_;
};

}  // namespace pbvr
