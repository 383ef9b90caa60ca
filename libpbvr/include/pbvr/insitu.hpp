// pbvr: the in-situ context, for a solver that renders its own mesh and
// fields while it runs (the C API, pbvr/pbvr.h, wraps this class).
//
// What is read in place: the context builds its Scene with
// SceneArrays::Borrow, so float32 coordinates given as three packed arrays,
// int32 tets and float32 packed fields are read where the solver keeps them,
// with no copy; any other layout (double, strided, interleaved, int64) is
// converted once into the context's own arrays, and FrameStats::bytesConverted
// of the next frame says how many bytes that took.
//
// The lifetime rule (InSituOptions::snapshotFields relaxes it for fields):
// every array shared with the context is read by
// shareMesh/shareField (validation, volumes, range) and, when it was read in
// place, again by every render() until the mesh or field is shared anew or the
// context is destroyed. Between two calls the solver may write new values into
// a shared field only if it calls updateField(name) (or shareField again)
// before the next render(); values written without that render an image of
// mixed values (never a crash: indices are validated when shared, and a mesh
// whose coordinates change needs shareMesh).
//
// render() returns when the image is complete; renderAsync() (CUDA) when the
// frame is enqueued, and waitFrame() ends it.
//
// Host or GPU memory: arrays CUDA reports as device (or managed) memory of
// the current device are read on the GPU, where they are, by a context on the
// CUDA backend: validation, volumes, bounds and the field's range run as
// kernels, and frames upload nothing (bytesUploaded 0). A mesh's arrays and
// its fields must all be in one memory.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr {
namespace detail {
class TimeBudgetController;
}

/// How much time the renderer may take (at most one of the two non-zero).
/// Measured on the GPU with CUDA events (FrameStats::gpuMs) on the CUDA
/// backend, as the frame's wall time on the CPU.
struct TimeBudget {
  /// Milliseconds per frame; 0: no such limit.
  double msPerFrame = 0.0;
  /// Share of the wall time between the starts of two frames, in (0, 1):
  /// the target is share * that interval (0.1: rendering takes about 10% of
  /// the solver's wall time), the frame's time being what it cost the
  /// solver (InSituFrameReport::frameMs). When a frame of the fewest
  /// particles the controller allows still costs more, calls are skipped
  /// (they render nothing and keep the last image) until enough solver time
  /// has passed for the frames to take the share. 0: no such limit.
  double share = 0.0;
  bool active() const { return msPerFrame > 0.0 || share > 0.0; }
};

/// What the time budget did in the last frame.
struct InSituFrameReport {
  std::uint64_t particleBudget = 0;  // the budget (or opacity-mode cap) the frame used
  double renderMs = 0.0;             // the renderer's measured time (GPU on CUDA)
  /// What the frame cost the solver: the larger of renderMs and the wall time
  /// spent in the context's frame calls (render, or renderAsync and the wait
  /// that ended the frame, which include launches and the image's download).
  double frameMs = 0.0;
  double solverMs = 0.0;    // wall time from the previous frame's end to this one's start
  double intervalMs = 0.0;  // wall time from the previous frame's start to this one's
  double targetMs = 0.0;    // what the controller aimed at (0 without a budget)
  /// frameMs / intervalMs: the share of the time the renderer took.
  double share = 0.0;
  /// A share budget skipped this call: it rendered nothing, and the image,
  /// stats and the fields above are the last frame's.
  bool skipped = false;
  /// Calls skipped since the time budget was set.
  std::uint64_t skippedCalls = 0;
};

struct InSituOptions {
  BackendKind backend = BackendKind::Auto;
  /// Average the frames while the field, TF, camera and settings stay
  /// (ProgressiveRenderer): a paused solver gets a converging image.
  bool progressive = false;
  /// CUDA backend: the solver's cudaStream_t to render on (in its order, at
  /// its priority), or null for a stream of pbvr's own at the lowest priority.
  void* cudaStream = nullptr;
  /// Snapshot the fields: shareField and updateField copy the field's values
  /// into the context's own buffer (on the GPU, device to device) before they
  /// return, so the solver may overwrite its array at once, even while a
  /// frame is in flight. The copies are counted in FrameStats::bytesConverted.
  /// The mesh is still read in place.
  bool snapshotFields = false;
};

class InSituContext {
 public:
  /// Throws BackendUnavailableError when `options.backend` cannot run here.
  explicit InSituContext(const InSituOptions& options = {});
  ~InSituContext();
  InSituContext(const InSituContext&) = delete;
  InSituContext& operator=(const InSituContext&) = delete;

  BackendKind backend() const;

  /// Shares the mesh: validated, volumes and bounds computed; the fields
  /// shared before are dropped (they belonged to the old points). Throws
  /// InvalidMeshError (the context keeps its previous mesh).
  void shareMesh(const PointsView& points, const TetsView& tets);
  /// Adds a field, or replaces the one of that name (a new pointer or the
  /// same one with new values: an update, which recomputes only the field's
  /// range and per-cell data). The first field shared is selected. Throws
  /// InvalidArgumentError before shareMesh, InvalidMeshError for a bad field.
  void shareField(std::string_view name, const ArrayView& values);
  /// The field `name` has new values in the arrays already shared.
  void updateField(std::string_view name);
  void selectField(std::string_view name);

  /// The view: Camera::frame of the mesh's bounds until set.
  void setCamera(const Camera& camera);
  /// Default: the "rainbow" preset over the selected field's range. With
  /// TfRange::Field the table spans the selected field's range of each frame
  /// (which an update may change), else the TF's own range.
  enum class TfRange { Fixed, Field };
  void setTransferFunction(const TransferFunction& tf, TfRange range = TfRange::Fixed);
  /// The settings' particleBudget is the most the time budget may choose.
  void setSettings(const RenderSettings& settings);
  /// Sizes each frame's particle budget (paper mode) or cap (opacity mode)
  /// from the measured time of the frames before, damped, so that frames
  /// settle at the budget's time (see src/insitu/time_budget.hpp). Throws
  /// InvalidArgumentError for a negative, non-finite or >= 1 share, or both
  /// limits set. With progressive frames, a budget change restarts the run.
  void setTimeBudget(const TimeBudget& budget);
  const InSituFrameReport& report() const { return report_; }
  /// Progressive contexts: each render() averages frames until `rule` stops
  /// it (ProgressiveRenderer::renderUntil: a target error, a time budget, a
  /// frame limit); while the field and view stay, later calls refine the
  /// same run. Default: one frame a call. Throws InvalidArgumentError without
  /// InSituOptions::progressive or for a bad rule.
  void setStopRule(const StopRule& rule);
  const RenderSettings& settings() const { return settings_; }

  /// Renders a frame of the selected field. Throws InvalidArgumentError when
  /// no mesh or field was shared, or for settings the renderer rejects.
  const Image& render();
  /// The same, asynchronous on the CUDA backend: returns once the frame is
  /// enqueued; it starts on the GPU after `waitEvent` (a cudaEvent_t the
  /// solver recorded after writing the arrays; null: at once). The shared
  /// arrays are read until frameReady() is true or waitFrame() returns;
  /// image() and stats() are the frame's after waitFrame(). A frame in flight
  /// is finished by the next call that renders. Progressive frames and the
  /// CPU render before returning.
  void renderAsync(void* waitEvent = nullptr);
  bool frameReady();
  void waitFrame();
  /// False when a share budget would skip a render() called now (or its
  /// last frame is still in flight): a solver that asks first skips its
  /// updateField calls too. True without a share budget.
  bool frameDue();
  /// The last frame's image (the progressive mean when progressive) and stats.
  const Image& image() const;
  const FrameStats& stats() const { return stats_; }
  /// The last frame's image in GPU memory (ImageMemory::Device on the CUDA
  /// backend, not progressive), valid until the next frame; else null.
  const Rgba* deviceImage() const { return progressive_ ? nullptr : frame_.devicePixels; }
  /// Frames averaged into image() (1 unless progressive).
  int frameCount() const;

 private:
  struct SharedField {
    std::string name;
    ArrayView values;
  };
  SharedField& field(std::string_view name);
  void rebuildScene();
  /// True for GPU memory of the context's device; throws for GPU memory the
  /// context cannot read (CPU backend, another device).
  bool inGpuMemory(const void* pointer, const std::string& what) const;
  Scene withField(const FieldView& field) const;

  Renderer renderer_;
  std::optional<ProgressiveRenderer> progressive_;
  Frame frame_;
  FrameStats stats_;
  std::optional<Scene> mesh_;   // the mesh with the first field (its meshId is kept)
  std::optional<Scene> scene_;  // the mesh with the selected field's current values
  std::vector<SharedField> fields_;
  std::string selected_;
  std::optional<Camera> camera_;
  TransferFunction tf_ = TransferFunction::preset("rainbow");
  TfRange tfRange_ = TfRange::Field;
  RenderSettings settings_;
  std::int64_t pendingConverted_ = 0;  // bytes converted since the last frame
  TimeBudget timeBudget_;
  std::optional<StopRule> stopRule_;
  std::unique_ptr<detail::TimeBudgetController> controller_;
  InSituFrameReport report_;
  std::optional<std::chrono::steady_clock::time_point> lastFrameStart_, lastFrameEnd_;
  double frameCallMs_ = 0.0;  // wall time in the frame in flight's calls
  bool deferred_ = false;     // the frame in the making was skipped at least once
  bool skipFrame(std::chrono::steady_clock::time_point now) const;
  bool inFlight_ = false;
  std::string stoppedBy_;
  bool snapshotFields_ = false;
};

}  // namespace pbvr
