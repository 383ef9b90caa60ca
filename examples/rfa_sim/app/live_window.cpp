#include "live_window.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pbvr_gui/live_view.hpp"
#include "rfa/arrhenius.hpp"

namespace rfa::app {
namespace {

class WindowFeed : public StepObserver {
 public:
  WindowFeed(pbvr::gui::LiveView& view, std::string field)
      : view_(view), field_(std::move(field)) {}

  void beforeStep(long step, double time) override {
    // A closed window stops nothing: the treatment goes on to write its outputs.
    if (open_) open_ = view_.beginStep(step, time);
  }
  void afterStep(long step, const TreatmentRun& run) override {
    if (!open_ || !view_.publishDue(step)) return;
    // Host copies of the field (the window copies them again, to float).
    std::vector<double> values;
    if (field_ == "death") {
      values = run.damage();
      for (double& v : values) v = deathProbability(v);
    } else {
      values = run.temperatureK();
      for (double& v : values) v -= 273.15;
    }
    view_.publishField(field_ == "death" ? "death_probability" : "temperature_c",
                       pbvr::ArrayView::of(values.data(), static_cast<std::int64_t>(values.size())),
                       step, run.time());
  }
  void finished() override { view_.solverFinished(); }

 private:
  pbvr::gui::LiveView& view_;
  std::string field_;
  bool open_ = true;
};

}  // namespace

bool liveWindowAvailable() {
  return true;
}

int runWithLiveWindow(const Mesh& mesh, const std::string& field,
                      const std::function<int(StepObserver&)>& treatment) {
  if (std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr)
    throw std::runtime_error("--gui needs a display (DISPLAY is not set)");
  pbvr::gui::LiveView view({.title = "pbvr-rfa"});
  view.setMesh(pbvr::PointsView::interleaved(mesh.points.data(), mesh.pointCount()),
               pbvr::TetsView::of(mesh.tets.data(), mesh.tetCount()));
  WindowFeed feed(view, field);
  int status = 1;
  std::exception_ptr failure;
  std::thread solver([&] {
    try {
      status = treatment(feed);
    } catch (...) {
      failure = std::current_exception();
    }
    feed.finished();
  });
  std::exception_ptr windowFailure;
  try {
    view.run();
  } catch (...) {
    windowFailure = std::current_exception();
  }
  solver.join();
  if (failure) std::rethrow_exception(failure);
  if (windowFailure) std::rethrow_exception(windowFailure);
  return status;
}

}  // namespace rfa::app
