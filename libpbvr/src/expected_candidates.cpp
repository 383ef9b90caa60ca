// pbvr: a scene's share of a frame's expected candidates on the host, for
// backends without a pass of their own (the CUDA backend: the sum is the
// CPU's CellBounds sum, which the bound kernel's equals bit for bit, since
// both run core/particle.hpp's cellBound and add in fixed point).
#include "backend.hpp"
#include "budget_inputs.hpp"
#include "core/superimpose.hpp"
#include "cpu/cell_bounds.hpp"
#include "cpu/parallel_for.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {

Sum128 Backend::expectedCandidateSum(const Scene& scene, const FramePlan& plan) {
  if (scene.onDevice())
    throw InvalidArgumentError(
        "the expected candidates of a scene in GPU memory are not computed on the host; "
        "render a part of a mesh from host arrays");
  const int threads = resolveThreadCount(plan.threads);
  const TfView tf = plan.tfView(plan.tfTable->data());
  std::vector<Rgba> vertexColor;
  if (plan.classification == kPre) {
    vertexColor.resize(scene.scalar().size());
    parallelFor(threads, scene.pointCount(), 16384, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t p = begin; p < end; ++p)
        vertexColor[p] = classifyVertex(tf, scene.scalar()[p]);
    });
  }
  const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                    plan.density};
  CellBounds bounds;
  BudgetCache cache;
  bounds.update(scene, plan, particleFrame, vertexColor.data(), threads,
                BoundInputs::of(scene, plan), cache);
  return bounds.candidateSum();
}

}  // namespace pbvr::detail
