#include "pbvr/insitu.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "backend.hpp"
#include "device_scene.hpp"
#include "insitu/time_budget.hpp"
#include "mesh_analysis.hpp"
#include "pbvr/error.hpp"

namespace pbvr {
namespace {
double milliseconds(std::chrono::steady_clock::time_point from,
                    std::chrono::steady_clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}
// The time budget never asks for fewer particles (a frame of almost none is
// of no use, and its time is the frame's fixed cost).
constexpr std::uint64_t kMinimumTimedBudget = 10'000;
}  // namespace

InSituContext::InSituContext(const InSituOptions& options)
    : renderer_(options.backend), snapshotFields_(options.snapshotFields) {
  if (options.progressive) progressive_.emplace(renderer_.backend());
}

InSituContext::~InSituContext() {
  try {
    waitFrame();  // the GPU may still read the arrays and buffers about to go
  } catch (...) {
    // A destructor must not throw; the frame's error has no one to go to.
  }
}

BackendKind InSituContext::backend() const {
  return renderer_.backend();
}

bool InSituContext::inGpuMemory(const void* pointer, const std::string& what) const {
  int device = 0;
  if (detail::pointerMemory(pointer, &device) != detail::PointerMemory::Device) return false;
  if (renderer_.backend() != BackendKind::Cuda)
    throw UnsupportedError(what + " is in GPU memory, but this context renders on the " +
                           std::string(backendName(renderer_.backend())) +
                           ": create it with the CUDA backend, or share host memory");
  if (const int current = detail::currentCudaDevice(); device != current)
    throw InvalidArgumentError(what + " is in the memory of CUDA device " + std::to_string(device) +
                               ", but the context renders on device " + std::to_string(current));
  return true;
}

void InSituContext::shareMesh(const PointsView& points, const TetsView& tets) {
  waitFrame();  // the frame in flight reads the arrays these replace
  const bool device = inGpuMemory(points.x.data, "the x coordinates");
  if (inGpuMemory(points.y.data, "the y coordinates") != device ||
      inGpuMemory(points.z.data, "the z coordinates") != device ||
      inGpuMemory(tets.data, "the tets") != device)
    throw InvalidArgumentError(
        "the mesh's arrays are partly in host and partly in GPU memory: share them all from one");
  Scene mesh = device ? detail::DeviceSceneBuilder::mesh(points, tets)
                      : Scene(points, tets, SceneArrays::Borrow);
  pendingConverted_ += mesh.bytesConverted();
  mesh_.emplace(std::move(mesh));
  fields_.clear();
  selected_.clear();
  scene_.reset();
  if (progressive_) progressive_->reset();
}

Scene InSituContext::withField(const FieldView& field) const {
  const bool device = inGpuMemory(field.values.data, "field '" + field.name + "'");
  if (device != mesh_->onDevice())
    throw InvalidArgumentError("field '" + field.name + "' is in " + (device ? "GPU" : "host") +
                               " memory, the mesh in " + (device ? "host" : "GPU") +
                               " memory: share both from one");
  return device ? detail::DeviceSceneBuilder::withField(*mesh_, field, snapshotFields_)
                : Scene(*mesh_, field, snapshotFields_ ? SceneArrays::Copy : SceneArrays::Borrow);
}

InSituContext::SharedField& InSituContext::field(std::string_view name) {
  for (SharedField& f : fields_)
    if (f.name == name) return f;
  std::string names;
  for (const SharedField& f : fields_) names += (names.empty() ? "" : ", ") + f.name;
  throw InvalidArgumentError("no field '" + std::string(name) +
                             "' was shared (fields: " + (names.empty() ? "none" : names) + ")");
}

void InSituContext::shareField(std::string_view name, const ArrayView& values) {
  waitFrame();  // the frame in flight reads the arrays these replace
  if (!mesh_) throw InvalidArgumentError("share the mesh before its fields");
  if (name.empty()) throw InvalidArgumentError("a field needs a name");
  const FieldView view{std::string(name), values};
  const bool selected = selected_.empty() || selected_ == name;
  if (selected) {
    // Validates before anything changes.
    Scene scene = withField(view);
    pendingConverted_ += scene.bytesConverted();
    scene_.emplace(std::move(scene));
    selected_ = std::string(name);
  } else if (mesh_->onDevice()) {
    withField(view);  // validated on the device; converted again when selected
  } else {
    detail::checkField(view, mesh_->pointCount());
  }
  auto existing = std::find_if(fields_.begin(), fields_.end(),
                               [&](const SharedField& f) { return f.name == name; });
  if (existing != fields_.end())
    existing->values = values;
  else
    fields_.push_back({std::string(name), values});
}

void InSituContext::updateField(std::string_view name) {
  const SharedField& shared = field(name);
  shareField(shared.name, shared.values);
}

void InSituContext::selectField(std::string_view name) {
  waitFrame();  // the frame in flight reads the arrays these replace
  const SharedField& shared = field(name);
  if (shared.name == selected_) return;
  Scene scene = withField(FieldView{shared.name, shared.values});
  pendingConverted_ += scene.bytesConverted();
  scene_.emplace(std::move(scene));
  selected_ = shared.name;
}

void InSituContext::setCamera(const Camera& camera) {
  camera.validate();
  camera_ = camera;
}

void InSituContext::setTransferFunction(const TransferFunction& tf, TfRange range) {
  tf_ = tf;
  tfRange_ = range;
}

void InSituContext::setSettings(const RenderSettings& settings) {
  settings.validate();
  settings_ = settings;
  if (controller_) controller_->setMaximum(settings.particleBudget);
}

void InSituContext::setStopRule(const StopRule& rule) {
  if (!progressive_)
    throw InvalidArgumentError(
        "a stop rule needs a progressive context (InSituOptions::progressive)");
  rule.validate();
  stopRule_ = rule;
}

void InSituContext::setTimeBudget(const TimeBudget& budget) {
  if (!std::isfinite(budget.msPerFrame) || budget.msPerFrame < 0.0)
    throw InvalidArgumentError("time budget: msPerFrame " + std::to_string(budget.msPerFrame) +
                               " must be finite and >= 0");
  if (!std::isfinite(budget.share) || budget.share < 0.0 || budget.share >= 1.0)
    throw InvalidArgumentError("time budget: share " + std::to_string(budget.share) +
                               " must be in [0, 1)");
  if (budget.msPerFrame > 0.0 && budget.share > 0.0)
    throw InvalidArgumentError("time budget: set msPerFrame or share, not both");
  timeBudget_ = budget;
  report_.skippedCalls = 0;
  deferred_ = false;
  if (!budget.active()) {
    controller_.reset();
  } else if (!controller_) {
    // The user's budget is the most the controller asks for; it starts there.
    controller_ = std::make_unique<detail::TimeBudgetController>(settings_.particleBudget,
                                                                 kMinimumTimedBudget);
  }
}

const Image& InSituContext::render() {
  renderAsync(nullptr);
  waitFrame();
  return image();
}

void InSituContext::renderAsync(void* waitEvent) {
  waitFrame();
  if (!mesh_) throw InvalidArgumentError("no mesh was shared");
  if (!scene_) throw InvalidArgumentError("no field was shared");
  TransferFunction tf = tf_;
  if (tfRange_ == TfRange::Field) {
    // A constant (or nearly constant) field: a range of at least 1e-6 of its
    // magnitude (and 1e-30), so that the table's float step stays finite.
    const float lo = scene_->scalarMin();
    const float narrowest = std::max(1e-30f, 1e-6f * std::abs(lo));
    const float hi = scene_->scalarMax() - lo >= narrowest ? scene_->scalarMax() : lo + narrowest;
    tf.setRange(lo, hi);
  }
  const Camera camera = camera_.value_or(
      Camera::frame(scene_->bounds(), static_cast<double>(settings_.width) / settings_.height));
  const auto start = std::chrono::steady_clock::now();
  if (skipFrame(start)) {
    deferred_ = true;
    ++report_.skippedCalls;
    report_.skipped = true;
    return;
  }
  const std::uint64_t skippedCalls = report_.skippedCalls;
  report_ = {};
  report_.skippedCalls = skippedCalls;
  if (lastFrameEnd_) report_.solverMs = milliseconds(*lastFrameEnd_, start);
  if (lastFrameStart_) report_.intervalMs = milliseconds(*lastFrameStart_, start);
  RenderSettings settings = settings_;
  if (controller_) settings.particleBudget = controller_->budget();
  report_.particleBudget = settings.particleBudget;
  if (progressive_) {
    // The running mean needs each frame's image: progressive frames are synchronous.
    StopReason reason = StopReason::Frames;
    if (stopRule_) {
      // The frames continue the run while nothing changed: a later call refines it.
      progressive_->renderUntil(*scene_, tf, camera, settings, *stopRule_, &reason);
      stoppedBy_ = stopReasonName(reason);
    } else {
      progressive_->renderNext(*scene_, tf, camera, settings);
    }
  } else {
    renderer_.renderAsync(*scene_, tf, camera, settings, frame_, waitEvent);
  }
  lastFrameStart_ = start;
  frameCallMs_ = milliseconds(start, std::chrono::steady_clock::now());
  inFlight_ = true;
}

bool InSituContext::frameDue() {
  if (!controller_ || timeBudget_.share <= 0.0) return true;
  if (inFlight_) {
    if (!frameReady()) return false;
    waitFrame();
  }
  const bool skip = skipFrame(std::chrono::steady_clock::now());
  deferred_ = deferred_ || skip;
  return !skip;
}

bool InSituContext::skipFrame(std::chrono::steady_clock::time_point now) const {
  // Only a share budget whose controller cannot go lower skips, and only
  // while the solver's time since the last frame is below what makes that
  // frame's cost the share: frame / (frame + solver) <= s.
  if (!controller_ || timeBudget_.share <= 0.0 || !lastFrameEnd_ || frameCount() == 0) return false;
  if (!controller_->atMinimum()) return false;
  const double s = timeBudget_.share;
  return milliseconds(*lastFrameEnd_, now) < report_.frameMs * (1.0 - s) / s;
}

bool InSituContext::frameReady() {
  return !inFlight_ || progressive_ || renderer_.frameReady();
}

void InSituContext::waitFrame() {
  if (!inFlight_) return;
  inFlight_ = false;
  const auto waitStart = std::chrono::steady_clock::now();
  if (progressive_) {
    stats_ = progressive_->lastStats();
    stats_.stoppedBy = stopRule_ ? stoppedBy_ : "";
  } else {
    renderer_.finishFrame();
    stats_ = frame_.stats;
  }
  lastFrameEnd_ = std::chrono::steady_clock::now();
  frameCallMs_ += milliseconds(waitStart, *lastFrameEnd_);
  report_.renderMs = stats_.gpuMs > 0.0 ? stats_.gpuMs : stats_.totalMs;
  report_.frameMs = std::max(report_.renderMs, frameCallMs_);
  if (report_.intervalMs > 0.0) report_.share = report_.frameMs / report_.intervalMs;
  if (controller_) {
    // A share s of the time between frames: frame = s * interval. (No
    // target before the first interval is known.) A frame that skipping
    // deferred met its share by the wait, at the fewest particles: it leaves
    // the budget there, which its long interval would otherwise raise.
    if (timeBudget_.msPerFrame > 0.0) {
      report_.targetMs = timeBudget_.msPerFrame;
      controller_->update(report_.renderMs, report_.targetMs);
    } else {
      report_.targetMs = timeBudget_.share * report_.intervalMs;
      if (!deferred_) controller_->update(report_.frameMs, report_.targetMs);
    }
  }
  deferred_ = false;
  stats_.bytesConverted = static_cast<std::uint64_t>(pendingConverted_);
  pendingConverted_ = 0;
}

const Image& InSituContext::image() const {
  return progressive_ ? progressive_->average() : frame_.image;
}

int InSituContext::frameCount() const {
  if (progressive_) return progressive_->frameCount();
  return frame_.image.pixels.empty() ? 0 : 1;
}

}  // namespace pbvr
