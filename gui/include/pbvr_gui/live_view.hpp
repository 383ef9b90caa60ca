// pbvr-view's window beside a running solver (coupled mode).
//
// The window runs on the main thread (GLFW requires it) and renders on a
// thread of its own; the solver runs on another thread and hands over its
// field after the steps the panel's render interval picks. Handing over
// copies the values (float) and returns: the solver never waits for the
// window or for a frame. The panel pauses, resumes and single-steps the
// solver (the only time beginStep() blocks is while the user has paused it)
// and sets the render interval and the renderer's time budget.
//
//   pbvr::gui::LiveView view({.title = "pbvr-rfa"});
//   view.setMesh(points, tets);              // before run(); copied
//   std::thread solver([&] {
//     for (long step = 0; step < steps && view.beginStep(step, t); ++step) {
//       advance();                           // the solver's own work
//       if (view.publishDue(step)) view.publishField("T", ArrayView::of(T, n), step, t);
//     }
//     view.solverFinished();
//   });
//   int status = view.run();                 // until the window closes
//   solver.join();
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "pbvr/mesh.hpp"
#include "pbvr/renderer.hpp"

namespace pbvr::gui {

struct LiveViewOptions {
  std::string title = "pbvr-view";
  int width = 1280;
  int height = 800;
  BackendKind backend = BackendKind::Auto;
  /// A settings file (tools/common/view_settings.hpp) to start from; empty: defaults.
  std::string settingsPath;
  /// As pbvr-view's --log and --screenshot-dir.
  std::string logPath;
  std::string screenshotDir = ".";
};

class LiveView {
 public:
  explicit LiveView(LiveViewOptions options = {});
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  /// The mesh, copied (call before run()). Throws InvalidMeshError.
  void setMesh(const PointsView& points, const TetsView& tets);

  // --- the solver's thread ---

  /// Call before each step: returns false once the window has closed (the
  /// solver may stop, or go on without it). Blocks only while the user has
  /// paused the solver, until resumed, single-stepped or closed.
  bool beginStep(long step, double time);
  /// True when `step` is one the render interval asks for.
  bool publishDue(long step) const;
  /// Copies the field (one value per point, converted to float) for the
  /// window; the newest replaces one not yet rendered. Never waits for a frame.
  void publishField(std::string_view name, const ArrayView& values, long step, double time);
  /// The solver is done: the panel says so and stops offering steps.
  void solverFinished();

  // --- the main thread ---

  /// Opens the window and runs it until it is closed; returns 0, or throws
  /// pbvr::Error when no window can be opened (no display) or no mesh was set.
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbvr::gui
