#include "insitu/time_budget.hpp"

#include <algorithm>
#include <cmath>

namespace pbvr::detail {

void TimeBudgetController::setMaximum(std::uint64_t maximum) {
  maximum_ = maximum;
  minimum_ = std::min(minimum_, maximum);
  budget_ = std::clamp(budget_, minimum_, maximum_);
}

std::uint64_t TimeBudgetController::update(double measuredMs, double targetMs) {
  if (!(measuredMs > 0.0) || !(targetMs > 0.0) || !std::isfinite(measuredMs) ||
      !std::isfinite(targetMs))
    return budget_;  // nothing measured (or no target): keep the budget
  const double p = static_cast<double>(budget_);
  if (lastBudget_ > 0) {
    const double q = static_cast<double>(lastBudget_);
    if (std::abs(p / q - 1.0) > 0.1) {
      const double slope = (measuredMs - lastMs_) / (p - q);
      if (slope > 0.0) {
        const double fixed =
            std::clamp(measuredMs - slope * p, 0.0, 0.95 * std::min(measuredMs, lastMs_));
        fixedMs_ = fixedMs_ > 0.0 ? 0.5 * (fixedMs_ + fixed) : fixed;
      }
    }
  }
  lastBudget_ = budget_;
  lastMs_ = measuredMs;
  fixedMs_ = std::min(fixedMs_, 0.95 * measuredMs);
  if (std::abs(targetMs / measuredMs - 1.0) <= kDeadBand) return budget_;
  // Below the fixed cost no budget reaches the target: the minimum at once
  // (halving from a 2M budget took 8 frames of the fixed cost and more).
  if (targetMs <= fixedMs_) {
    budget_ = minimum_;
    return budget_;
  }
  const double ratio = (targetMs - fixedMs_) / (measuredMs - fixedMs_);
  const double step = std::clamp(std::pow(ratio, kGain), 0.5, 2.0);
  const double next = std::round(p * step);
  budget_ = static_cast<std::uint64_t>(
      std::clamp(next, static_cast<double>(minimum_), static_cast<double>(maximum_)));
  return budget_;
}

}  // namespace pbvr::detail
