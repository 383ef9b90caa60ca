// pbvr-rfa --gui: pbvr-view's window (gui/, pbvr::gui::LiveView) beside the
// running treatment. The treatment runs on a thread of its own and hands the
// window its field after the steps the panel's render interval picks; the
// window runs on the main thread until it is closed. The solver never waits
// for it (but while the user has paused it).
#pragma once

#include <functional>
#include <string>

#include "rfa/mesh.hpp"
#include "step_observer.hpp"

namespace rfa::app {

/// True when this pbvr-rfa was built with the GUI.
bool liveWindowAvailable();

/// Opens the window on `mesh`, runs `treatment` (given the observer that feeds
/// the window) on another thread, and returns its status once both the
/// treatment has ended and the window is closed; rethrows the treatment's
/// failure. `field`: "death" or "temperature", the one shown.
int runWithLiveWindow(const Mesh& mesh, const std::string& field,
                      const std::function<int(StepObserver&)>& treatment);

}  // namespace rfa::app
