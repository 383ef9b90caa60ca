// pbvr-view: the UI loop.
#include "viewer_app.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "gl_image.hpp"
#include "panel.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr_gui/orbit_control.hpp"
#include "view_settings.hpp"
#ifdef PBVR_GUI_CUDA_INTEROP
#include "cuda_gl_image.hpp"
#endif

namespace pbvr::gui {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kUiFrameMs = 1000.0 / 60.0;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

enum class Drag { None, Orbit, Pan };

struct Input {
  Drag drag = Drag::None;
  int button = 0;
  bool screenshot = false;
  bool image = false;  // F11: the last frame's image and settings
};

void handleKeys(Window& window, ViewerState& state, Input& input) {
  const std::vector<Window::KeyPress> keys = window.takeKeys();
  if (ImGui::GetIO().WantCaptureKeyboard) return;  // typing into a text field
  for (const Window::KeyPress& press : keys) {
    const bool ctrl = (press.mods & GLFW_MOD_CONTROL) != 0;
    int& level = state.view.render.subpixelLevel;
    switch (press.key) {
      case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window.handle(), GLFW_TRUE);
        break;
      case GLFW_KEY_Q:
        if (ctrl) glfwSetWindowShouldClose(window.handle(), GLFW_TRUE);
        break;
      case GLFW_KEY_F1:
      case GLFW_KEY_H:
        state.showHelp = !state.showHelp;
        break;
      case GLFW_KEY_TAB:
        state.showPanel = !state.showPanel;
        break;
      case GLFW_KEY_R:
        resetView(state.view.camera);
        break;
      case GLFW_KEY_LEFT_BRACKET:
        level = std::max(level - 1, 1);
        break;
      case GLFW_KEY_RIGHT_BRACKET:
        level = std::min(level + 1, 16);
        break;
      case GLFW_KEY_P:
        state.view.progressive = !state.view.progressive;
        break;
      case GLFW_KEY_F11:
        input.image = true;
        break;
      case GLFW_KEY_F12:
        input.screenshot = true;
        break;
      case GLFW_KEY_SPACE:
        if (state.coupled) state.coupled->setPaused(!state.coupled->paused);
        break;
      case GLFW_KEY_N:
        if (state.coupled) state.coupled->grantStep();
        break;
      default:
        break;
    }
  }
}

void handleMouse(ViewerState& state, Input& input, const Bounds& bounds, int width, int height) {
  const ImGuiIO& io = ImGui::GetIO();
  const double aspect = static_cast<double>(width) / std::max(height, 1);
  if (input.drag == Drag::None && !io.WantCaptureMouse) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      input.drag = io.KeyShift ? Drag::Pan : Drag::Orbit;
      input.button = ImGuiMouseButton_Left;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
      input.drag = Drag::Pan;
      input.button = ImGuiMouseButton_Right;
    }
  }
  if (input.drag != Drag::None) {
    if (!ImGui::IsMouseDown(input.button)) {
      input.drag = Drag::None;
    } else if (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) {
      if (input.drag == Drag::Orbit)
        orbit(state.view.camera, io.MouseDelta.x, io.MouseDelta.y);
      else
        pan(state.view.camera, bounds, aspect, io.MouseDelta.x, io.MouseDelta.y, height);
    }
  }
  if (!io.WantCaptureMouse && io.MouseWheel != 0.0f)
    zoom(state.view.camera, bounds, aspect, io.MouseWheel);
}

void writeScreenshot(const std::string& path, int width, int height) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = &rgba[static_cast<std::size_t>(height - 1 - y) * width * 4];
    for (int x = 0; x < width; ++x)
      image.at(x, y) = {row[4 * x] / 255.0f, row[4 * x + 1] / 255.0f, row[4 * x + 2] / 255.0f,
                        1.0f};
  }
  writePng(path, image);
}

/// The last finished frame's pixels as PNG (the renderer's image, not the
/// window) and, beside it, the settings it was rendered with, its progressive
/// frame count the frames it had accumulated: `pbvr-render --settings` of that
/// file renders the same RGB (the viewer's alpha is opaque; with the time
/// budget on, the particle budget varied frame to frame and it cannot).
/// Returns what to show on the panel.
std::string writeFrameImage(const std::string& stem, const FinishedFrame& frame) {
  if (frame.onDevice)
    return "the image is on the GPU (CUDA-OpenGL): turn progressive frames on to write it";
  Image image(frame.width, frame.height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const std::uint8_t* p = &frame.rgba[4 * i];
    image.pixels[i] = {p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, 1.0f};
  }
  tools::ViewSettings view = frame.view;
  view.render.width = frame.width;
  view.render.height = frame.height;
  view.progressive = true;
  view.progressiveFrames = std::max(frame.framesAccumulated, 1);
  writePng(stem + ".png", image);
  tools::writeViewSettings(stem + ".json", view);
  return "wrote " + stem + ".png and .json (" + std::to_string(view.progressiveFrames) + " frames)";
}

class Log {
 public:
  explicit Log(const std::string& path) {
    if (path.empty()) return;
    file_.open(path, std::ios::app);
    if (!file_) throw FileError("cannot write the log file '" + path + "'");
  }
  void write(const nlohmann::json& line) {
    if (file_.is_open()) file_ << line.dump() << std::endl;  // flushed: the test reads it live
  }

 private:
  std::ofstream file_;
};

// The frame's own view (the UI's may be newer while a frame is in flight).
nlohmann::json frameLine(const ViewerState& state) {
  const FinishedFrame& f = state.frame;
  nlohmann::json opacity = nlohmann::json::array();
  for (const tools::OpacityPoint& p : f.view.tf.opacity) opacity.push_back({p.t, p.alpha});
  return {{"frame_serial", f.viewSerial},
          {"width", f.width},
          {"height", f.height},
          {"frames_accumulated", f.framesAccumulated},
          {"subpixel_level", f.view.render.subpixelLevel},
          {"particles_generated", f.stats.particlesGenerated},
          {"particles_culled", f.stats.particlesCulled},
          {"particles_emitted", f.stats.particlesEmitted},
          {"render_ms", f.wallMs},
          {"azimuth", f.view.camera.azimuthDegrees},
          {"elevation", f.view.camera.elevationDegrees},
          {"opacity", opacity},
          {"tf_canvas", state.tfCanvas},
          {"ui_fps", state.uiFps},
          {"ui_ms", state.uiMs},
          {"error", state.renderError}};
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(p * static_cast<double>(values.size() - 1))];
}

}  // namespace

int runViewer(Window& window, ViewerState& state, RenderWorker& worker, const AppOptions& options) {
  GLFWwindow* handle = window.handle();
  GlImage image;
#ifdef PBVR_GUI_CUDA_INTEROP
  CudaGlImage cudaImage;
  worker.setDeviceSink([&cudaImage](const Rgba* pixels, int width, int height) {
    cudaImage.stage(pixels, width, height);
  });
#endif
  Log log(options.logPath);
  Input input;
  std::optional<tools::ViewSettings> sent;
  std::uint64_t serial = 0;
  int screenshots = 0, images = 0;
  std::vector<double> busyIntervals;  // UI frame intervals while the renderer works
  auto lastFrameStart = Clock::now();
  auto lastRenderFrame = Clock::now();
  long uiFrames = 0;

  while (!glfwWindowShouldClose(handle)) {
    const auto frameStart = Clock::now();
    const double interval =
        std::chrono::duration<double, std::milli>(frameStart - lastFrameStart).count();
    lastFrameStart = frameStart;
    const bool rendering = worker.busy();
    if (uiFrames > 0 && rendering) busyIntervals.push_back(interval);
    ++uiFrames;
    state.uiFps = 0.9 * state.uiFps + 0.1 * (interval > 0.0 ? 1000.0 / interval : 0.0);

    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();

    int width = 0, height = 0;
    glfwGetFramebufferSize(handle, &width, &height);
    if (state.resizeWindow) {
      glfwSetWindowSize(handle, state.view.render.width, state.view.render.height);
      state.resizeWindow = false;
    } else if (width > 0 && height > 0) {
      // The image fills the window: a resize renders at the new size.
      state.view.render.width = width;
      state.view.render.height = height;
    }
    handleKeys(window, state, input);
    handleMouse(state, input, worker.bounds(), width, height);

    if (worker.takeFrame(state.frame)) {
      state.haveFrame = true;
      image.upload(state.frame);
      const double sinceLast = msSince(lastRenderFrame);
      lastRenderFrame = Clock::now();
      state.renderFps = 0.8 * state.renderFps + 0.2 * (sinceLast > 0 ? 1000.0 / sinceLast : 0.0);
      log.write(frameLine(state));
    }
#ifdef PBVR_GUI_CUDA_INTEROP
    try {
      cudaImage.present(image);
    } catch (const Error& error) {
      state.renderError = error.what();
    }
#endif
    state.renderError = worker.error();
    if (state.haveFrame) {
      ImGui::GetBackgroundDrawList()->AddImage(
          reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(image.texture())), ImVec2(0, 0),
          ImVec2(static_cast<float>(image.width()), static_cast<float>(image.height())));
    }
    if (state.showPanel) drawPanel(state, static_cast<float>(width), static_cast<float>(height));
    if (state.showHelp) drawHelp(state, static_cast<float>(width), static_cast<float>(height));
    ImGui::Render();
    glViewport(0, 0, width, height);
    const Rgba& bg = state.view.render.background;
    glClearColor(bg.r, bg.g, bg.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (input.image && state.haveFrame) {
      input.image = false;
      char name[32];
      std::snprintf(name, sizeof name, "/pbvr-view-image-%03d", ++images);
      const std::string stem = options.screenshotDir + name;
      try {
        state.message = writeFrameImage(stem, state.frame);
        log.write({{"image", stem}, {"frames_accumulated", state.frame.framesAccumulated}});
      } catch (const Error& error) {
        state.message = error.what();
      }
    }
    if (input.screenshot) {
      input.screenshot = false;
      char name[32];
      std::snprintf(name, sizeof name, "/pbvr-view-%03d.png", ++screenshots);
      const std::string path = options.screenshotDir + name;
      try {
        writeScreenshot(path, width, height);
        state.message = "wrote " + path;
        log.write({{"screenshot", path}, {"frames_accumulated", state.frame.framesAccumulated}});
      } catch (const Error& error) {
        state.message = error.what();
      }
    }
    glfwSwapBuffers(handle);

    if (!sent || *sent != state.view) {
      worker.setView(state.view, ++serial);
      sent = state.view;
    }
    const double work = msSince(frameStart);
    state.uiMs = 0.9 * state.uiMs + 0.1 * work;
    if (work < kUiFrameMs) glfwWaitEventsTimeout((kUiFrameMs - work) / 1000.0);
  }
  std::printf(
      "pbvr-view: %ld UI frames; while rendering %zu, interval median %.1f ms, 95th percentile "
      "%.1f ms, max %.1f ms\n",
      uiFrames, busyIntervals.size(), percentile(busyIntervals, 0.5),
      percentile(busyIntervals, 0.95), percentile(busyIntervals, 1.0));
  return 0;
}

}  // namespace pbvr::gui
