// pbvr-view's coupled mode.
#include "pbvr_gui/live_view.hpp"

#include <mutex>
#include <optional>

#include "coupled_state.hpp"
#include "pbvr/error.hpp"
#include "render_worker.hpp"
#include "viewer_app.hpp"
#include "viewer_state.hpp"
#include "window.hpp"

namespace pbvr::gui {

struct LiveView::Impl {
  LiveViewOptions options;
  CoupledState coupled;
  std::shared_ptr<TetMesh> mesh;
  // Fields published before run() starts the render thread wait here.
  std::mutex mutex;
  RenderWorker* worker = nullptr;
  std::optional<FieldData> early;
};

LiveView::LiveView(LiveViewOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
}

LiveView::~LiveView() = default;

void LiveView::setMesh(const PointsView& points, const TetsView& tets) {
  auto mesh = std::make_shared<TetMesh>();
  validateMesh({points, tets, {}});
  mesh->xyz.resize(static_cast<std::size_t>(points.count()) * 3);
  for (std::int64_t i = 0; i < points.count(); ++i) {
    mesh->xyz[3 * i + 0] = points.x.at(i);
    mesh->xyz[3 * i + 1] = points.y.at(i);
    mesh->xyz[3 * i + 2] = points.z.at(i);
  }
  mesh->tets.resize(static_cast<std::size_t>(tets.cellCount) * 4);
  for (std::int64_t c = 0; c < tets.cellCount; ++c)
    for (int k = 0; k < 4; ++k) mesh->tets[4 * c + k] = tets.index(c, k);
  impl_->mesh = std::move(mesh);
}

bool LiveView::beginStep(long step, double time) {
  CoupledState& c = impl_->coupled;
  c.step = step;
  c.time = time;
  if (c.windowClosed) return false;
  if (!c.paused) return true;
  std::unique_lock lock(c.mutex);
  c.resume.wait(lock, [&c] { return !c.paused || c.stepsGranted > 0 || c.windowClosed; });
  if (c.windowClosed) return false;
  if (c.paused) --c.stepsGranted;
  return true;
}

bool LiveView::publishDue(long step) const {
  const int interval = impl_->coupled.renderInterval;
  return interval <= 1 || step % interval == 0;
}

void LiveView::publishField(std::string_view name, const ArrayView& values, long step,
                            double time) {
  FieldData field;
  field.name = name;
  field.step = step;
  field.time = time;
  field.values.resize(static_cast<std::size_t>(values.count));
  for (std::int64_t i = 0; i < values.count; ++i)
    field.values[i] = static_cast<float>(values.at(i));
  impl_->coupled.publishedStep = step;
  std::lock_guard lock(impl_->mutex);
  if (impl_->worker)
    impl_->worker->setField(std::move(field));
  else
    impl_->early = std::move(field);
}

void LiveView::solverFinished() {
  impl_->coupled.solverFinished = true;
}

int LiveView::run() {
  if (!impl_->mesh) throw InvalidArgumentError("LiveView::run: no mesh (call setMesh first)");
  const LiveViewOptions& o = impl_->options;
  ViewerState state;
  if (!o.settingsPath.empty()) state.view = tools::readViewSettings(o.settingsPath);
  state.view.render.width = o.width;
  state.view.render.height = o.height;
  state.coupled = &impl_->coupled;
  Window window(o.title, o.width, o.height);
  RenderWorker worker(impl_->mesh, o.backend, 0, wakeUi);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->worker = &worker;
    if (impl_->early) worker.setField(std::move(*impl_->early));
    impl_->early.reset();
  }
  int status = 0;
  try {
    status = runViewer(window, state, worker, {o.logPath, o.screenshotDir});
  } catch (...) {
    std::lock_guard lock(impl_->mutex);
    impl_->worker = nullptr;
    impl_->coupled.closeWindow();
    throw;
  }
  std::lock_guard lock(impl_->mutex);
  impl_->worker = nullptr;
  impl_->coupled.closeWindow();
  return status;
}

}  // namespace pbvr::gui
