// pbvr-rfa built without the GUI: --gui says so.
#include <stdexcept>

#include "live_window.hpp"

namespace rfa::app {

bool liveWindowAvailable() {
  return false;
}

int runWithLiveWindow(const Mesh&, const std::string&, const std::function<int(StepObserver&)>&) {
  throw std::runtime_error("this pbvr-rfa was built without the GUI (PBVR_WITH_GUI)");
}

}  // namespace rfa::app
