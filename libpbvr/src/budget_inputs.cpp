#include "budget_inputs.hpp"

#include <cstring>
#include <type_traits>
#include <utility>

namespace pbvr::detail {
namespace {

template <typename T>
bool sameObjectBits(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

}  // namespace

BoundInputs BoundInputs::of(const Scene& scene, const FramePlan& plan) {
  BoundInputs inputs;
  inputs.sceneId = scene.id();
  inputs.classification = plan.classification;
  inputs.density = plan.density;
  if (plan.density == kOpacityDensity) inputs.projection = wholeWindow(plan.projection);
  inputs.table = *plan.tfTable;
  const TfView tf = plan.tfView(nullptr);
  inputs.tfRangeMin = tf.rangeMin;
  inputs.tfScale = tf.scale;
  inputs.candidatesPerBoundVolume = plan.candidatesPerBoundVolume;
  return inputs;
}

bool BoundInputs::sameAs(const BoundInputs& other) const {
  return sceneId == other.sceneId && classification == other.classification &&
         density == other.density && sameObjectBits(projection, other.projection) &&
         table.size() == other.table.size() &&
         std::memcmp(table.data(), other.table.data(), table.size() * sizeof(Rgba)) == 0 &&
         sameObjectBits(tfRangeMin, other.tfRangeMin) && sameObjectBits(tfScale, other.tfScale) &&
         sameObjectBits(candidatesPerBoundVolume, other.candidatesPerBoundVolume);
}

void BudgetCache::boundsMade(BoundInputs inputs) {
  bounds_ = std::move(inputs);
  haveBounds_ = true;
  haveMeans_ = haveCounts_ = false;
}

void BudgetCache::meansMade(std::uint64_t budget, const DomainKey& domain) {
  meansBudget_ = budget;
  domain_ = domain;
  haveMeans_ = true;
}

void BudgetCache::countsMade(std::uint64_t seed, std::uint64_t budget) {
  seed_ = seed;
  budget_ = budget;
  haveCounts_ = true;
}

}  // namespace pbvr::detail
