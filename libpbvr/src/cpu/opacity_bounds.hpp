// pbvr: the CPU backend's per-cell density bounds (opacity-correct mode).
//
// A cell's bound g (core/particle.hpp opacityCellBound) depends on the cell,
// the TF, the classification and the view, not on the frame's seed: the
// frames of a progressive run, which differ only in the seed, share them. They
// are therefore kept with the inputs they were computed from and recomputed
// only when one of those changes (ARCHITECTURE.md, decision 4); on Blunt Fin
// that is 7 of the 12 ms of a frame's budget stage.
#pragma once

#include <cstdint>
#include <vector>

#include "backend.hpp"
#include "core/particle.hpp"
#include "cpu/host_buffer.hpp"
#include "pbvr/scene.hpp"

namespace pbvr::detail {

class OpacityBounds {
 public:
  /// The bounds of every cell for this frame's inputs; `vertexColor` is the
  /// TF applied at the vertices (pre-classification only).
  void update(const Scene& scene, const FramePlan& plan, const ParticleFrame& particleFrame,
              const Rgba* vertexColor, int threads);
  const double* bounds() const { return bounds_.data(); }
  /// The sum of the cells' expected candidates, exact (in 128-bit fixed
  /// point), so that it does not depend on the thread count.
  double expectedCandidates() const { return expectedCandidates_; }

 private:
  struct Inputs {
    std::uint64_t sceneId = 0;
    int classification = -1;
    ProjectionView projection{};
    std::vector<Rgba> table;  // TF table as the kernels read it
    float tfRangeMin = 0.0f, tfScale = 0.0f;
    double candidatesPerBoundVolume = 0.0;
  };
  static bool sameBits(const Inputs& a, const Inputs& b);

  Inputs inputs_;
  bool valid_ = false;
  HostBuffer<double> bounds_;
  double expectedCandidates_ = 0.0;
};

}  // namespace pbvr::detail
