// pbvr: what a frame's per-cell bounds and counts are computed from.
//
// The bounds (core/particle.hpp cellBound) depend on the scene, the TF, the
// classification and, in opacity-correct mode only, the view; the counts and
// their prefix sum also on the seed and the budget. A backend keeps both and
// recomputes only what a change of these inputs invalidates: a camera move in
// paper mode, or the frames of a progressive run (which differ in the seed),
// reuse the bounds (docs/architecture.md, decision 6); a camera move in paper mode
// with the same seed also reuses the counts.
#pragma once

#include <cstdint>
#include <vector>

#include "backend.hpp"
#include "pbvr/scene.hpp"

namespace pbvr::detail {

struct BoundInputs {
  std::uint64_t sceneId = 0;
  int classification = -1;
  int density = -1;
  ProjectionView projection{};  // opacity-correct mode only; zero in paper mode
  std::vector<Rgba> table;      // the TF table as the kernels read it
  float tfRangeMin = 0.0f, tfScale = 0.0f;
  double candidatesPerBoundVolume = 0.0;

  static BoundInputs of(const Scene& scene, const FramePlan& plan);
  /// Bitwise equality: equal bits give equal bounds. A difference only in the
  /// sign of a zero, or in padding, makes a needless recomputation, never a
  /// stale bound.
  bool sameAs(const BoundInputs& other) const;
};

/// What a part of a mesh's means depend on beyond its own inputs: the whole
/// mesh's expected candidates, which the cap scales by (FramePlan::
/// domainCandidates).
struct DomainKey {
  bool given = false;
  std::uint64_t hi = 0, lo = 0;
  static DomainKey of(const FramePlan& plan) {
    return {plan.domainCandidates, plan.domainCandidateSum.hi, plan.domainCandidateSum.lo};
  }
  bool operator==(const DomainKey&) const = default;
};

/// Remembers the inputs of the bounds and counts a backend holds.
class BudgetCache {
 public:
  /// True when the bounds held were computed from `inputs`.
  bool boundsValid(const BoundInputs& inputs) const {
    return haveBounds_ && bounds_.sameAs(inputs);
  }
  /// True when, in addition, the cells' means were made with this budget
  /// (a backend that keeps means apart from the counts: a new seed redraws
  /// only the counts).
  bool meansValid(const BoundInputs& inputs, std::uint64_t budget, const DomainKey& domain) const {
    return haveMeans_ && boundsValid(inputs) && meansBudget_ == budget && domain_ == domain;
  }
  /// True when, in addition, the counts were made with this seed and budget.
  bool countsValid(const BoundInputs& inputs, std::uint64_t seed, std::uint64_t budget,
                   const DomainKey& domain) const {
    return haveCounts_ && meansValid(inputs, budget, domain) && seed_ == seed && budget_ == budget;
  }
  void boundsMade(BoundInputs inputs);
  void meansMade(std::uint64_t budget, const DomainKey& domain);
  void countsMade(std::uint64_t seed, std::uint64_t budget);
  /// Before recomputing into the buffers: they no longer match anything.
  void invalidate() { haveBounds_ = haveMeans_ = haveCounts_ = false; }
  void invalidateMeans() { haveMeans_ = haveCounts_ = false; }
  void invalidateCounts() { haveCounts_ = false; }

 private:
  BoundInputs bounds_;
  bool haveBounds_ = false, haveMeans_ = false, haveCounts_ = false;
  std::uint64_t meansBudget_ = 0, seed_ = 0, budget_ = 0;
  DomainKey domain_;
};

}  // namespace pbvr::detail
