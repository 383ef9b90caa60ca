// pbvr-view: the render thread.
#include "render_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <sys/resource.h>
#include <unistd.h>

#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/scene.hpp"
#include "tf_design.hpp"

namespace pbvr::gui {
namespace {

constexpr int kHistogramBins = 128;
constexpr int kRenderNice = 10;

// As pbvr-render's setRange: the view's range, else the field's, widened
// when constant (a TF needs min < max).
std::pair<float, float> tfRange(const tools::ViewSettings& view, float fieldMin, float fieldMax) {
  auto [low, high] = view.range ? *view.range : std::pair{fieldMin, fieldMax};
  if (low == high) {
    const float halfWidth = std::max(std::abs(low) * 1e-3f, 1e-6f);
    low -= halfWidth;
    high += halfWidth;
  }
  return {low, high};
}

TimeBudget timeBudget(const tools::ViewSettings& view) {
  TimeBudget budget;
  if (view.timeBudgetMode == tools::TimeBudgetMode::MsPerFrame && view.timeBudgetValue > 0.0)
    budget.msPerFrame = view.timeBudgetValue;
  if (view.timeBudgetMode == tools::TimeBudgetMode::Share && view.timeBudgetValue > 0.0)
    budget.share = view.timeBudgetValue;
  return budget;
}

}  // namespace

RenderWorker::RenderWorker(std::shared_ptr<const TetMesh> mesh, BackendKind backend, int threads,
                           std::function<void()> onFrame)
    : mesh_(std::move(mesh)), threads_(threads), onFrame_(std::move(onFrame)) {
  // A mesh without a field: its bounds and the unit distance pbvr-render
  // takes from it (scene_input.cpp's formula over the same Scene bounds).
  const TetMeshView view = mesh_->view();
  const Scene scene(view.points, view.tets);
  bounds_ = scene.bounds();
  const Bounds& b = bounds_;
  const double diagonal = std::hypot(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
  meshUnitDistance_ =
      diagonal / std::cbrt(static_cast<double>(std::max<std::int64_t>(scene.cellCount(), 1)));
  makeContext(backend);
  thread_ = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RenderWorker::makeContext(BackendKind backend) {
  InSituOptions options;
  options.backend = backend;
  options.progressive = true;
  context_ = std::make_unique<InSituContext>(options);
  const TetMeshView view = mesh_->view();
  context_->shareMesh(view.points, view.tets);
  std::lock_guard lock(mutex_);
  backendInUse_ = context_->backend();
}

void RenderWorker::setDeviceSink(DeviceSink sink) {
  std::lock_guard lock(mutex_);
  deviceSink_ = std::move(sink);
}

void RenderWorker::setView(const tools::ViewSettings& view, std::uint64_t serial) {
  {
    std::lock_guard lock(mutex_);
    pendingView_ = view;
    pendingSerial_ = serial;
  }
  wake_.notify_all();
}

void RenderWorker::setField(FieldData field) {
  {
    std::lock_guard lock(mutex_);
    pendingField_ = std::move(field);
  }
  wake_.notify_all();
}

bool RenderWorker::takeFrame(FinishedFrame& frame) {
  std::lock_guard lock(mutex_);
  if (!haveReady_) return false;
  std::swap(frame, ready_);
  haveReady_ = false;
  return true;
}

std::string RenderWorker::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

bool RenderWorker::busy() const {
  std::lock_guard lock(mutex_);
  return rendering_ || refining_ || pendingView_ || pendingField_;
}

BackendKind RenderWorker::backend() const {
  std::lock_guard lock(mutex_);
  return backendInUse_;
}

bool RenderWorker::wantsFrame() const {
  return pendingView_ || pendingField_ || refining_;
}

void RenderWorker::run() {
  // Below the UI thread: on a machine with few cores the window stays fluid
  // while the renderer takes what is left. Linux gives each thread its own
  // nice value, and the CPU backend's pool threads started from here inherit it.
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kRenderNice);
  for (;;) {
    bool fieldChanged = false, viewChanged = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || wantsFrame(); });
      if (stop_) return;
      if (pendingField_) {
        field_ = std::move(*pendingField_);
        pendingField_.reset();
        fieldUnshared_ = true;
      }
      if (pendingView_) {
        view_ = std::move(*pendingView_);
        serial_ = pendingSerial_;
        pendingView_.reset();
        haveView_ = viewChanged = true;
      }
      rendering_ = true;
    }
    // A field that came before the first view is shared with that view's frame.
    fieldChanged = fieldUnshared_;
    if (haveView_ && !field_.values.empty()) renderOne(view_, serial_, fieldChanged, viewChanged);
    std::lock_guard lock(mutex_);
    rendering_ = false;
  }
}

void RenderWorker::renderOne(const tools::ViewSettings& view, std::uint64_t serial,
                             bool fieldChanged, bool viewChanged) {
  std::string error;
  bool more = false;
  try {
    if (fieldChanged) {
      const auto [low, high] = std::minmax_element(field_.values.begin(), field_.values.end());
      fieldMin_ = *low;
      fieldMax_ = *high;
      context_->shareField(
          field_.name,
          ArrayView::of(field_.values.data(), static_cast<std::int64_t>(field_.values.size())));
      context_->selectField(field_.name);
      fieldUnshared_ = false;
    }
    const auto [rangeMin, rangeMax] = tfRange(view, fieldMin_, fieldMax_);
    if (fieldChanged || viewChanged) {
      RenderSettings settings = view.render;
      settings.threads = threads_;
      if (view.unitDistanceFromMesh) settings.unitDistance = meshUnitDistance_;
      DeviceSink sink;
      {
        std::lock_guard lock(mutex_);
        sink = deviceSink_;
      }
      const bool toDevice = sink && !view.progressive && context_->backend() == BackendKind::Cuda;
      settings.imageMemory = toDevice ? ImageMemory::Device : ImageMemory::Host;
      context_->setSettings(settings);
      context_->setTransferFunction(tools::buildTransferFunction(view.tf, rangeMin, rangeMax),
                                    InSituContext::TfRange::Fixed);
      context_->setCamera(tools::orbitCamera(
          view.camera, bounds_,
          static_cast<double>(settings.width) / static_cast<double>(settings.height)));
      context_->setTimeBudget(timeBudget(view));
    }
    const auto start = std::chrono::steady_clock::now();
    const Image& image = context_->render();
    back_.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    back_.onDevice = context_->deviceImage() != nullptr;
    if (back_.onDevice) {
      std::lock_guard lock(mutex_);
      deviceSink_(context_->deviceImage(), view.render.width, view.render.height);
      back_.rgba.clear();
    } else {
      back_.rgba.resize(image.pixels.size() * 4);
      for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        const Rgba& p = image.pixels[i];
        back_.rgba[4 * i + 0] = toByte(p.r);
        back_.rgba[4 * i + 1] = toByte(p.g);
        back_.rgba[4 * i + 2] = toByte(p.b);
        back_.rgba[4 * i + 3] = 255;  // RGB is over the background already
      }
    }
    back_.width = view.render.width;
    back_.height = view.render.height;
    back_.stats = context_->stats();
    back_.report = context_->report();
    back_.framesAccumulated = context_->frameCount();
    back_.viewSerial = serial;
    back_.view = view;
    if (fieldChanged || viewChanged)
      histogram_ = computeHistogram(field_.values, rangeMin, rangeMax, kHistogramBins);
    back_.histogram = histogram_;
    back_.rangeMin = rangeMin;
    back_.rangeMax = rangeMax;
    back_.step = field_.step;
    back_.time = field_.time;
    more = view.progressive && context_->frameCount() < view.progressiveFrames;
  } catch (const CudaError& failure) {
    // A GPU lost mid-run: the CPU carries on with the same view.
    error = std::string("GPU failure, continuing on the CPU: ") + failure.what();
    try {
      makeContext(BackendKind::Cpu);
      std::lock_guard lock(mutex_);
      if (!pendingField_) pendingField_ = field_;
      if (!pendingView_) {
        pendingView_ = view;
        pendingSerial_ = serial;
      }
    } catch (const Error& again) {
      error += std::string("; the CPU failed too: ") + again.what();
    }
  } catch (const Error& failure) {
    error = failure.what();  // shown in the window; the next change tries again
  } catch (const std::bad_alloc&) {
    error = "out of memory rendering this view";
  }
  {
    std::lock_guard lock(mutex_);
    error_ = error;
    refining_ = more;
    if (error.empty()) {
      std::swap(back_, ready_);
      haveReady_ = true;
    }
  }
  if (onFrame_) onFrame_();
}

}  // namespace pbvr::gui
