#include "cpu/opacity_bounds.hpp"

#include <cstring>
#include <mutex>
#include <type_traits>
#include <utility>

#include "core/budget.hpp"
#include "cpu/parallel_for.hpp"

namespace pbvr::detail {
namespace {

// Bitwise equality: equal bits give equal bounds. A difference only in the
// sign of a zero, or in padding, makes a needless recomputation, never a
// stale bound.
template <typename T>
bool sameObjectBits(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

}  // namespace

bool OpacityBounds::sameBits(const Inputs& a, const Inputs& b) {
  return a.sceneId == b.sceneId && a.classification == b.classification &&
         sameObjectBits(a.projection, b.projection) && a.table.size() == b.table.size() &&
         std::memcmp(a.table.data(), b.table.data(), a.table.size() * sizeof(Rgba)) == 0 &&
         sameObjectBits(a.tfRangeMin, b.tfRangeMin) && sameObjectBits(a.tfScale, b.tfScale) &&
         sameObjectBits(a.candidatesPerBoundVolume, b.candidatesPerBoundVolume);
}

void OpacityBounds::update(const Scene& scene, const FramePlan& plan,
                           const ParticleFrame& particleFrame, const Rgba* vertexColor,
                           int threads) {
  Inputs inputs;
  inputs.sceneId = scene.id();
  inputs.classification = plan.classification;
  inputs.projection = plan.projection;
  inputs.table = *plan.tfTable;
  inputs.tfRangeMin = particleFrame.tf.rangeMin;
  inputs.tfScale = particleFrame.tf.scale;
  inputs.candidatesPerBoundVolume = plan.candidatesPerBoundVolume;
  if (valid_ && sameBits(inputs, inputs_)) return;

  valid_ = false;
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
      const double bound = volume[c] > 0.0 ? opacityCellBound(view, c, particleFrame) : 0.0;
      bounds[c] = bound;
      local.add(fixedMean(opacityCellMean(volume[c], bound, plan.candidatesPerBoundVolume)));
    }
    const std::lock_guard<std::mutex> lock(sumMutex);
    sum.add(local);
  });
  expectedCandidates_ = fixedTotal(sum.hi, sum.lo);
  inputs_ = std::move(inputs);
  valid_ = true;
}

}  // namespace pbvr::detail
