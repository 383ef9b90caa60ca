// pbvr-view: the UI loop on the main thread. Each UI frame handles input,
// takes the render thread's newest finished frame if there is one (never
// waiting for one), draws it under the panel and sends the view when it
// changed; frames are paced at 60 Hz and woken early by events.
#pragma once

#include <string>

#include "render_worker.hpp"
#include "viewer_state.hpp"
#include "window.hpp"

namespace pbvr::gui {

struct AppOptions {
  /// A JSON line per frame shown (the stats, the view, the TF editor's
  /// place in the window) and per screenshot: what the window test reads.
  std::string logPath;
  /// Where F12 writes pbvr-view-NNN.png.
  std::string screenshotDir = ".";
};

/// Runs until the window closes (Escape, Ctrl+Q, the close button); prints
/// the UI frame times on stdout at the end. Returns the exit status.
int runViewer(Window& window, ViewerState& state, RenderWorker& worker, const AppOptions& options);

}  // namespace pbvr::gui
