// What the treatment's time loop tells a watcher (the live window of
// --gui): before each step, after it, and when the run ends.
#pragma once

#include "treatment.hpp"

namespace rfa::app {

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// Before step `step` (1-based) at time `time`; may block (a paused window).
  virtual void beforeStep(long step, double time) = 0;
  virtual void afterStep(long step, const TreatmentRun& run) = 0;
  /// The run has ended, after its last step or a failure (told by whoever
  /// started it, once its outputs are written).
  virtual void finished() = 0;
};

}  // namespace rfa::app
