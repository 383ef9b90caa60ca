// pbvr-view: the GLFW window with its OpenGL 3.3 context and Dear ImGui.
#pragma once

#include <string>
#include <vector>

struct GLFWwindow;

namespace pbvr::gui {

class Window {
 public:
  /// Throws pbvr::Error with GLFW's message when there is no display or no
  /// OpenGL 3.3 context.
  Window(const std::string& title, int width, int height);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }

  struct KeyPress {
    int key;   // GLFW_KEY_*
    int mods;  // GLFW_MOD_*
  };
  /// The keys pressed since the last call. ImGui 1.86 reads key state once a
  /// frame, so a press and release between two frames (xdotool's, a fast
  /// typist's) would be lost; GLFW's callback sees each one.
  std::vector<KeyPress> takeKeys();

 private:
  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);

  GLFWwindow* window_ = nullptr;
  std::vector<KeyPress> keys_;
};

/// Wakes the UI thread's event wait (any thread; GLFW initialised).
void wakeUi();

}  // namespace pbvr::gui
