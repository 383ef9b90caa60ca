// pbvr: the CPU backend's per-cell bounds (core/particle.hpp cellBound) and
// the exact sum of the cells' expected candidates.
//
// They are kept with the inputs they were computed from (budget_inputs.hpp)
// and recomputed only when one of those changes: the frames of a progressive
// run, and camera moves in paper mode, share them. On Blunt Fin that is 7 of
// the 12 ms of an opacity-correct frame's budget stage.
#pragma once

#include <cstdint>

#include "backend.hpp"
#include "budget_inputs.hpp"
#include "core/budget.hpp"
#include "core/particle.hpp"
#include "cpu/host_buffer.hpp"
#include "pbvr/scene.hpp"

namespace pbvr::detail {

class CellBounds {
 public:
  /// Makes the bounds of every cell for `inputs` unless `cache` says they are
  /// held; `vertexColor` is the TF applied at the vertices (pre-classification).
  void update(const Scene& scene, const FramePlan& plan, const ParticleFrame& particleFrame,
              const Rgba* vertexColor, int threads, const BoundInputs& inputs, BudgetCache& cache);
  const double* bounds() const { return bounds_.data(); }
  /// The sum of the cells' expected candidates, exact (in 128-bit fixed
  /// point), so that it does not depend on the thread count.
  double expectedCandidates() const { return expectedCandidates_; }
  /// The same sum in 128-bit fixed point (core/budget.hpp): a part of a mesh's share.
  const Sum128& candidateSum() const { return sum_; }

 private:
  Sum128 sum_;
  HostBuffer<double> bounds_;
  double expectedCandidates_ = 0.0;
};

}  // namespace pbvr::detail
