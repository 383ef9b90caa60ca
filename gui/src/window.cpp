// pbvr-view: creating and tearing down the window, GL context and ImGui.
#include "window.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <string>

#include "pbvr/error.hpp"

namespace pbvr::gui {
namespace {

std::string lastGlfwError() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "unknown GLFW error";
}

}  // namespace

Window::Window(const std::string& title, int width, int height) {
  if (!glfwInit()) throw Error("cannot open a window: " + lastGlfwError());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string error = lastGlfwError();
    glfwTerminate();
    throw Error("cannot open an OpenGL 3.3 window: " + error);
  }
  glfwMakeContextCurrent(window_);
  // The loop paces itself (60 Hz) and must not block in a swap while the
  // render thread's frames wait to be shown.
  glfwSwapInterval(0);
  // Before ImGui's backend, which chains to the callback it finds installed.
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, &Window::onKey);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

Window::~Window() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::onKey(GLFWwindow* window, int key, int, int action, int mods) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT)
    static_cast<Window*>(glfwGetWindowUserPointer(window))->keys_.push_back({key, mods});
}

std::vector<Window::KeyPress> Window::takeKeys() {
  std::vector<KeyPress> keys;
  keys.swap(keys_);
  return keys;
}

void wakeUi() {
  glfwPostEmptyEvent();
}

}  // namespace pbvr::gui
