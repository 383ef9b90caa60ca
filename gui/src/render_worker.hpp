// pbvr-view: the render thread. It owns an InSituContext (progressive, with
// the time-budget controller) and renders whenever the view or the field
// changes, refining progressive frames while nothing does. The UI thread
// hands it the latest view and field (the newest wins, nothing queues) and
// takes the last finished frame; neither ever waits for the other's work:
// the lock is held only to swap buffers.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pbvr/insitu.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr_gui/histogram.hpp"
#include "view_settings.hpp"

namespace pbvr::gui {

/// A field's values for the render thread, with where they came from.
struct FieldData {
  std::string name;
  std::vector<float> values;
  long step = -1;  // the solver's step (-1: a file's field)
  double time = 0.0;
};

/// The RGBA8 pixels a frame shows, converted on the render thread (row 0 at
/// the top, values written linearly as the PNG writer does).
struct FinishedFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  /// The image went to the device sink (CUDA, no progressive frames): `rgba`
  /// is empty.
  bool onDevice = false;
  FrameStats stats;
  InSituFrameReport report;
  int framesAccumulated = 0;
  double wallMs = 0.0;  // the render call's wall time
  std::uint64_t viewSerial = 0;
  tools::ViewSettings view;  // what the frame was rendered with
  Histogram histogram;       // of the field, over the TF's range
  float rangeMin = 0.0f, rangeMax = 1.0f;
  long step = -1;
  double time = 0.0;
};

class RenderWorker {
 public:
  /// `mesh` (its fields are ignored) stays owned by the worker. `threads`:
  /// the CPU backend's worker threads (the viewer leaves a core to the UI).
  /// `onFrame` runs on the render thread after each frame (to wake the UI).
  RenderWorker(std::shared_ptr<const TetMesh> mesh, BackendKind backend, int threads,
               std::function<void()> onFrame);
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  /// CUDA builds: receives each frame's float RGBA image in GPU memory (on
  /// the render thread, valid during the call) when the backend is CUDA and
  /// progressive frames are off, instead of a host copy. Set before frames.
  using DeviceSink = std::function<void(const Rgba* pixels, int width, int height)>;
  void setDeviceSink(DeviceSink sink);

  /// The view to render; `serial` identifies it in FinishedFrame.
  void setView(const tools::ViewSettings& view, std::uint64_t serial);
  /// The field to render (replaces any not yet taken).
  void setField(FieldData field);
  /// Swaps the newest finished frame into `frame`; false when there is none
  /// since the last call.
  bool takeFrame(FinishedFrame& frame);
  /// The last error (empty: the last frame succeeded).
  std::string error() const;
  /// True while the thread renders or has frames left to refine.
  bool busy() const;
  /// The backend frames run on (it becomes Cpu after a GPU failure).
  BackendKind backend() const;
  const Bounds& bounds() const { return bounds_; }
  /// ViewSettings::unitDistanceFromMesh's distance (pbvr-render's).
  double meshUnitDistance() const { return meshUnitDistance_; }

 private:
  void run();
  void makeContext(BackendKind backend);
  bool wantsFrame() const;  // under mutex_
  void renderOne(const tools::ViewSettings& view, std::uint64_t serial, bool fieldChanged,
                 bool viewChanged);

  std::shared_ptr<const TetMesh> mesh_;
  Bounds bounds_;
  double meshUnitDistance_ = 1.0;
  int threads_;
  std::function<void()> onFrame_;
  DeviceSink deviceSink_;
  std::unique_ptr<InSituContext> context_;  // used by the render thread only

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::optional<tools::ViewSettings> pendingView_;
  std::uint64_t pendingSerial_ = 0;
  std::optional<FieldData> pendingField_;
  bool refining_ = false;  // progressive frames remain for the current view
  bool rendering_ = false;
  bool haveReady_ = false;
  FinishedFrame ready_;
  std::string error_;
  BackendKind backendInUse_ = BackendKind::Cpu;

  // The render thread's own state.
  FieldData field_;
  bool fieldUnshared_ = false;  // field_ is not yet in the context
  float fieldMin_ = 0.0f, fieldMax_ = 1.0f;
  Histogram histogram_;  // recomputed when the field or the view changes
  tools::ViewSettings view_;
  std::uint64_t serial_ = 0;
  bool haveView_ = false;
  FinishedFrame back_;
  std::thread thread_;
};

}  // namespace pbvr::gui
