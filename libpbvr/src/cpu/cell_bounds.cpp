#include "cpu/cell_bounds.hpp"

#include <mutex>

#include "core/budget.hpp"
#include "cpu/parallel_for.hpp"

namespace pbvr::detail {

void CellBounds::update(const Scene& scene, const FramePlan& plan,
                        const ParticleFrame& particleFrame, const Rgba* vertexColor, int threads,
                        const BoundInputs& inputs, BudgetCache& cache) {
  if (cache.boundsValid(inputs)) return;
  cache.invalidate();
  const std::int64_t cells = scene.cellCount();
  bounds_.reserve(static_cast<std::uint64_t>(cells), "the per-cell bounds");
  const SceneView view{
      scene.px().data(),     scene.py().data(), scene.pz().data(), scene.tets().data(),
      scene.scalar().data(), vertexColor,       nullptr,           cells};
  const double* volume = scene.cellVolume().data();
  double* bounds = bounds_.data();
  std::mutex sumMutex;
  Sum128 sum;
  parallelFor(threads, cells, 4096, [&](std::int64_t begin, std::int64_t end) {
    Sum128 local;
    for (std::int64_t c = begin; c < end; ++c) {
      const double bound = volume[c] > 0.0 ? cellBound(view, c, particleFrame) : 0.0;
      bounds[c] = bound;
      local.add(fixedMean(cellMean(volume[c], bound, plan.candidatesPerBoundVolume)));
    }
    const std::lock_guard<std::mutex> lock(sumMutex);
    sum.add(local);
  });
  sum_ = sum;
  expectedCandidates_ = fixedTotal(sum.hi, sum.lo);
  cache.boundsMade(inputs);
}

}  // namespace pbvr::detail
