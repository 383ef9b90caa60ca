// pbvr: the in-situ context's time-budget controller.
//
// It sizes the particle budget (paper mode) or cap (opacity mode) so that a
// frame takes the renderer's target time: the target is either fixed
// milliseconds per frame, or a share s of the wall time between frames (the
// context passes s * interval / calls, the calls it skipped included, so
// that frame / (solver + frame) = s when the frames settle). At its minimum
// with frames still too slow, the context skips calls (insitu_context.cpp).
//
// A frame's time is about t = a + b * p: a fixed cost a (the superimposing
// of every pixel, launches) and a cost per particle. The controller keeps an
// estimate of a from the secant of the last two frames whose budgets differ
// by more than 10% (smoothed, clamped to [0, 0.95 t]) and moves the budget by
// p' = p * ((target - a) / (t - a))^gain, gain 0.7, the step clamped to
// [1/2, 2] and p to [minimum, maximum]; a target at or below a goes to the
// minimum at once. With a right, the particle part is
// proportional to p and the log error shrinks 0.3x a frame, approaching from
// one side (no overshoot); a pure power law in t would slow to a crawl where
// a dominates (a 2x cut of a frame that is 80% fixed cost took 17 frames).
// Measured times within +-2% of the target leave p unchanged, so timing noise
// does not make the budget wander.
#pragma once

#include <cstdint>

namespace pbvr::detail {

class TimeBudgetController {
 public:
  static constexpr double kGain = 0.7;
  static constexpr double kDeadBand = 0.02;

  /// `maximum`: the user's budget (the controller never asks for more).
  TimeBudgetController(std::uint64_t maximum, std::uint64_t minimum)
      : maximum_(maximum), minimum_(minimum < maximum ? minimum : maximum), budget_(maximum) {}

  std::uint64_t budget() const { return budget_; }
  /// True when the budget is as low as it goes: a frame still too slow can
  /// only be skipped.
  bool atMinimum() const { return budget_ <= minimum_; }
  void setMaximum(std::uint64_t maximum);

  /// After a frame that took `measuredMs` at budget() against `targetMs`:
  /// the budget for the next frame.
  std::uint64_t update(double measuredMs, double targetMs);

 private:
  std::uint64_t maximum_, minimum_, budget_;
  double fixedMs_ = 0.0;  // the estimate of a
  // The frame before: its budget and time (budget 0: none yet).
  std::uint64_t lastBudget_ = 0;
  double lastMs_ = 0.0;
};

}  // namespace pbvr::detail
