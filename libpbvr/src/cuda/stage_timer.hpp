// pbvr: the CUDA backend's stage timings, from events recorded in the
// frame's stream between its stages.
#pragma once

#include <cuda_runtime.h>

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "cuda/cuda_check.hpp"
#include "cuda/cuda_handles.hpp"

namespace pbvr::detail {

// The frame's start and one for each stage, with room to spare.
constexpr int kStageEvents = 12;
using StageEvents = std::array<CudaEvent, kStageEvents>;

/// One frame's stages. Each stage ends at an event; a stage that enqueued
/// nothing ends at the one before and reports 0 ms, so that every frame
/// lists the same stages without paying for events that time nothing (a
/// short frame's host issues them while the GPU waits). Untimed frames
/// record two events, the frame's start and end, and report no stages; both
/// report the frame's GPU time (gpuMs), which the in-situ time budget uses.
class StageTimer {
 public:
  /// Records the frame's start in `stream` (when timed).
  StageTimer(bool timed, const StageEvents& events, cudaStream_t stream)
      : timed_(timed), events_(events), stream_(stream) {
    markEnd(true);
  }

  /// Ends `stage`, with an event of its own when it enqueued work.
  void end(const char* stage, bool enqueued = true) {
    if (!timed_) return;
    names_.push_back(stage);
    markEnd(enqueued);
  }

  /// After the frame's last stage (an untimed frame's end event).
  void finish() {
    if (!timed_) markEnd(true);
  }

  /// Once the stream has synchronized: the frame's GPU milliseconds, from
  /// its start to its last recorded event.
  double gpuMs() const {
    float ms = 0.0f;
    if (recorded_ > 1)
      PBVR_CUDA_CHECK(cudaEventElapsedTime(&ms, events_[0].get(), events_[recorded_ - 1].get()));
    return ms;
  }

  /// Once the stream has synchronized: appends each stage's milliseconds.
  void report(std::vector<std::pair<std::string, double>>& stageMs) const {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      float ms = 0.0f;
      if (ends_[i + 1] != ends_[i])
        PBVR_CUDA_CHECK(
            cudaEventElapsedTime(&ms, events_[ends_[i]].get(), events_[ends_[i + 1]].get()));
      stageMs.emplace_back(names_[i], ms);
    }
  }

 private:
  void markEnd(bool enqueued) {
    if (enqueued) PBVR_CUDA_CHECK(cudaEventRecord(events_[recorded_++].get(), stream_));
    ends_.push_back(recorded_ - 1);
  }

  bool timed_;
  const StageEvents& events_;
  cudaStream_t stream_;
  std::vector<const char*> names_;
  // The event the frame's start ([0]) and each stage ([i + 1]) end at.
  std::vector<int> ends_;
  int recorded_ = 0;
};

}  // namespace pbvr::detail
