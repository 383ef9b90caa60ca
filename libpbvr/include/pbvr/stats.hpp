// pbvr: what a frame did and how long each stage took.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pbvr {

struct FrameStats {
  std::string backend;  // "cpu" or "cuda"
  std::string device;   // CPU thread count or GPU name
  std::int64_t cells = 0;
  std::int64_t cellsSkipped = 0;  // degenerate cells (no particles)
  /// "paper" or "opacity" (RenderSettings::density).
  std::string density = "paper";
  /// Expected candidates of the frame: in paper mode p_max weighted by each
  /// cell's largest opacity (cells the TF makes transparent get none); in
  /// opacity-correct mode what the density asks for, before the budget caps it.
  double expectedCandidates = 0.0;
  /// Opacity-correct mode: the factor the budget scaled the density by (1 when
  /// it did not bind; then the expected image is exact).
  double densityScale = 1.0;
  bool budgetCapped() const { return densityScale < 1.0; }
  /// True when the per-cell counts and their prefix sum of the previous frame
  /// were reused (same scene, TF, seed and budget, and in paper mode any camera).
  bool budgetReused = false;
  std::uint64_t particlesGenerated = 0;  // candidates of all cells
  /// Paper mode: candidates of cells wholly outside the view, never drawn.
  std::uint64_t particlesCulled = 0;
  std::uint64_t particlesEmitted = 0;    // kept by the opacity test
  std::uint64_t particlesProjected = 0;  // emitted and inside the view
  /// Bytes the frame copied from host to device memory: the CUDA backend's
  /// uploads of a new scene (only the field after a field update of a mesh
  /// it holds) and of a changed TF. 0 on the CPU.
  std::uint64_t bytesUploaded = 0;
  /// Bytes copied from device to host memory: the image, unless it stays on
  /// the device (ImageMemory::Device). 0 on the CPU.
  std::uint64_t bytesDownloaded = 0;
  /// Bytes of the caller's arrays converted into pbvr's own since the frame
  /// before (layouts the kernels cannot read in place; Scene::bytesConverted).
  /// Set by the in-situ context; Renderer::render leaves it 0.
  std::uint64_t bytesConverted = 0;
  /// CUDA backend: the frame's GPU time, from events at its start and end in
  /// its stream (0 on the CPU).
  double gpuMs = 0.0;
  /// Progressive frames (ProgressiveRenderer): the frames averaged so far,
  /// and the estimated RMSE of their mean image against its expected image
  /// over R, G and B (the standard error of the mean, from each pixel's
  /// variance over the frames); NaN before 2 frames. 1 and NaN for a frame
  /// alone.
  int framesAccumulated = 1;
  double estimatedRmse = std::numeric_limits<double>::quiet_NaN();
  /// What ended a render-until loop: "target_error", "time_budget" or
  /// "frames"; empty for frames rendered one at a time.
  std::string stoppedBy;
  /// Of framesAccumulated, those that rendered a region of the image where
  /// the error was (StopRule::adaptive).
  int regionFrames = 0;
  /// Milliseconds per stage, in pipeline order (stage names are backend specific).
  std::vector<std::pair<std::string, double>> stageMs;
  double totalMs = 0.0;

  /// Milliseconds of stage `name`, or 0 when it did not run.
  double stage(const std::string& name) const;
};

}  // namespace pbvr
