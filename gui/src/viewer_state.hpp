// pbvr-view: what the panel shows and edits, owned by the UI thread.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "coupled_state.hpp"
#include "render_worker.hpp"
#include "view_settings.hpp"

namespace pbvr::gui {

struct ViewerState {
  tools::ViewSettings view;  // edited by the panel and the mouse; sent when it changes
  std::vector<std::string> fieldNames;
  /// Standalone: makes the render thread take field `name` from the mesh.
  std::function<void(const std::string& name)> selectField;
  CoupledState* coupled = nullptr;  // null: standalone

  FinishedFrame frame;  // the frame on screen
  bool haveFrame = false;
  std::string renderError;  // the render thread's last error
  std::string message;      // the last file operation's result or error
  std::string settingsPath = "pbvr-view.json";
  std::string tfPath = "pbvr-view.tf";
  bool showHelp = false;
  bool showPanel = true;
  int draggedPoint = -1;            // the TF point under the mouse drag
  std::array<float, 4> tfCanvas{};  // x, y, w, h in window pixels (for the window test)
  double uiFps = 0.0, uiMs = 0.0;   // UI frames: rate and work time, smoothed
  double renderFps = 0.0;           // finished frames per second, smoothed
  std::string backendName;
  /// Asks the window to take the settings' size (after loading a file).
  bool resizeWindow = false;
};

}  // namespace pbvr::gui
