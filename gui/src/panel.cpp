// pbvr-view: the panel and the help panel.
#include "panel.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "pbvr/error.hpp"
#include "pbvr/transfer_function.hpp"
#include "pbvr_gui/tf_editor.hpp"

namespace pbvr::gui {
namespace {

void renderingSection(ViewerState& state) {
  RenderSettings& r = state.view.render;
  std::uint64_t budget = r.particleBudget;
  const std::uint64_t budgetMin = 10'000, budgetMax = 1'000'000'000;
  if (ImGui::SliderScalar("particles", ImGuiDataType_U64, &budget, &budgetMin, &budgetMax, "%llu",
                          ImGuiSliderFlags_Logarithmic))
    r.particleBudget = budget;
  ImGui::SameLine();
  ImGui::TextDisabled(r.density == DensityModel::OpacityCorrect ? "(cap)" : "");
  int mode = static_cast<int>(state.view.timeBudgetMode);
  ImGui::Combo("time budget", &mode, "off\0ms per frame\0share of the solver's time\0");
  state.view.timeBudgetMode = static_cast<tools::TimeBudgetMode>(mode);
  if (state.view.timeBudgetMode == tools::TimeBudgetMode::MsPerFrame) {
    float ms = static_cast<float>(state.view.timeBudgetValue > 0 ? state.view.timeBudgetValue : 30);
    ImGui::SliderFloat("ms per frame", &ms, 1.0f, 1000.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
    state.view.timeBudgetValue = ms;
  } else if (state.view.timeBudgetMode == tools::TimeBudgetMode::Share) {
    float share =
        static_cast<float>(state.view.timeBudgetValue > 0 && state.view.timeBudgetValue < 1
                               ? state.view.timeBudgetValue
                               : 0.1);
    ImGui::SliderFloat("share", &share, 0.01f, 0.9f, "%.2f");
    state.view.timeBudgetValue = share;
  } else {
    state.view.timeBudgetValue = 0.0;
  }
  ImGui::SliderInt("subpixel level", &r.subpixelLevel, 1, 8);
  int density = r.density == DensityModel::Paper ? 0 : 1;
  if (ImGui::Combo("density", &density, "paper (seed)\0opacity-correct\0"))
    r.density = density == 0 ? DensityModel::Paper : DensityModel::OpacityCorrect;
  if (r.density == DensityModel::OpacityCorrect) {
    ImGui::Checkbox("unit distance from mesh", &state.view.unitDistanceFromMesh);
    if (!state.view.unitDistanceFromMesh) {
      float unit = static_cast<float>(r.unitDistance);
      if (ImGui::SliderFloat("unit distance", &unit, 1e-3f, 100.0f, "%.4g",
                             ImGuiSliderFlags_Logarithmic))
        r.unitDistance = unit;
    }
  }
  int classification = static_cast<int>(r.classification);
  ImGui::Combo("classification", &classification, "post\0pre\0pixel\0");
  r.classification = static_cast<Classification>(classification);
  ImGui::Checkbox("depth enhancement", &r.depthEnhancement);
  if (r.depthEnhancement) ImGui::SliderFloat("depth strength", &r.depthStrength, 0.0f, 1.0f);
  ImGui::Checkbox("Gaussian 3x3", &r.gaussian);
  ImGui::Checkbox("progressive", &state.view.progressive);
  if (state.view.progressive) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120);
    ImGui::SliderInt("frames", &state.view.progressiveFrames, 1, 1024, "%d",
                     ImGuiSliderFlags_Logarithmic);
  }
  ImGui::ColorEdit3("background", &r.background.r, ImGuiColorEditFlags_NoInputs);
}

void fieldSection(ViewerState& state) {
  if (!state.fieldNames.empty()) {
    const std::string current =
        state.view.field.empty() ? state.fieldNames.front() : state.view.field;
    if (ImGui::BeginCombo("field", current.c_str())) {
      for (const std::string& name : state.fieldNames) {
        if (ImGui::Selectable(name.c_str(), name == current) && name != current) {
          state.view.field = name;
          state.view.range.reset();
          if (state.selectField) state.selectField(name);
        }
      }
      ImGui::EndCombo();
    }
  }
  bool fixed = state.view.range.has_value();
  if (ImGui::Checkbox("fixed range", &fixed)) {
    if (fixed)
      state.view.range = std::pair{state.frame.rangeMin, state.frame.rangeMax};
    else
      state.view.range.reset();
  }
  if (state.view.range) {
    float range[2] = {state.view.range->first, state.view.range->second};
    const float speed = std::max(std::abs(range[1] - range[0]) * 0.002f, 1e-6f);
    if (ImGui::DragFloat2("range", range, speed, 0.0f, 0.0f, "%.4g") && range[0] < range[1])
      state.view.range = std::pair{range[0], range[1]};
  } else {
    ImGui::TextDisabled("range %.4g .. %.4g (the field's)", state.frame.rangeMin,
                        state.frame.rangeMax);
  }
}

void tfSection(ViewerState& state) {
  tools::TfDesign& tf = state.view.tf;
  if (ImGui::BeginCombo("colour map", tf.colorMap.c_str())) {
    for (const std::string& name : TransferFunction::presetNames()) {
      if (ImGui::Selectable(name.c_str(), name == tf.colorMap)) {
        tf.colorMap = name;
        tf.colors.clear();
      }
    }
    ImGui::EndCombo();
  }
  drawTfEditor(state);
  ImGui::TextDisabled("drag a point; click to add; right-click to delete");
  ImGui::InputText("TF file", &state.tfPath);
  if (ImGui::Button("load TF")) {
    try {
      LoadedTf loaded = loadTfFile(state.tfPath);
      tf = std::move(loaded.design);
      if (loaded.range) state.view.range = loaded.range;
      state.message = "loaded " + state.tfPath;
    } catch (const Error& error) {
      state.message = error.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("save TF")) {
    try {
      saveTfFile(state.tfPath, tf, std::pair{state.frame.rangeMin, state.frame.rangeMax});
      state.message = "saved " + state.tfPath;
    } catch (const Error& error) {
      state.message = error.what();
    }
  }
}

void statsSection(ViewerState& state) {
  const FrameStats& s = state.frame.stats;
  ImGui::Text("backend %s (%s)", s.backend.c_str(), s.device.c_str());
  ImGui::Text("particles generated %llu", static_cast<unsigned long long>(s.particlesGenerated));
  ImGui::Text("          culled    %llu", static_cast<unsigned long long>(s.particlesCulled));
  ImGui::Text("          emitted   %llu", static_cast<unsigned long long>(s.particlesEmitted));
  ImGui::Text("frames accumulated %d, est. RMSE %.4f", state.frame.framesAccumulated,
              state.frame.stats.estimatedRmse);
  ImGui::Text("render %.1f ms/frame, %.1f frames/s", state.frame.wallMs, state.renderFps);
  ImGui::Text("UI %.0f frames/s, %.1f ms of work each", state.uiFps, state.uiMs);
  if (state.frame.report.intervalMs > 0.0)
    ImGui::Text("render share %.0f%% (budget %llu)", 100.0 * state.frame.report.share,
                static_cast<unsigned long long>(state.frame.report.particleBudget));
  if (s.gpuMs > 0.0) ImGui::Text("GPU %.2f ms", s.gpuMs);
  for (const auto& [stage, ms] : s.stageMs) ImGui::BulletText("%s %.2f ms", stage.c_str(), ms);
}

void settingsFileSection(ViewerState& state) {
  ImGui::InputText("settings", &state.settingsPath);
  if (ImGui::Button("save settings")) {
    try {
      tools::writeViewSettings(state.settingsPath, state.view);
      state.message = "saved " + state.settingsPath + " (pbvr-render --settings reads it)";
    } catch (const Error& error) {
      state.message = error.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("load settings")) {
    try {
      const std::string field = state.view.field;
      state.view = tools::readViewSettings(state.settingsPath);
      if (state.view.field != field && state.selectField) state.selectField(state.view.field);
      state.resizeWindow = true;
      state.message = "loaded " + state.settingsPath;
    } catch (const Error& error) {
      state.message = error.what();
    }
  }
}

void coupledSection(ViewerState& state) {
  CoupledState& c = *state.coupled;
  ImGui::Text("solver step %ld, t = %.4g%s", c.step.load(), c.time.load(),
              c.solverFinished ? " (finished)" : "");
  ImGui::Text("shown: step %ld", state.frame.step);
  if (c.paused) {
    if (ImGui::Button("resume")) c.setPaused(false);
    ImGui::SameLine();
    if (ImGui::Button("single step")) c.grantStep();
  } else if (ImGui::Button("pause")) {
    c.setPaused(true);
  }
  int interval = c.renderInterval;
  if (ImGui::SliderInt("render every N steps", &interval, 1, 100)) c.renderInterval = interval;
}

}  // namespace

void drawPanel(ViewerState& state, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(width - kPanelWidth, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, height));
  ImGui::Begin("pbvr-view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::PushItemWidth(170);
  if (!state.renderError.empty())
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", state.renderError.c_str());
  if (!state.message.empty()) ImGui::TextWrapped("%s", state.message.c_str());
  if (state.coupled && ImGui::CollapsingHeader("Solver", ImGuiTreeNodeFlags_DefaultOpen))
    coupledSection(state);
  if (ImGui::CollapsingHeader("Transfer function", ImGuiTreeNodeFlags_DefaultOpen))
    tfSection(state);
  if (ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) renderingSection(state);
  if (ImGui::CollapsingHeader("Field", ImGuiTreeNodeFlags_DefaultOpen)) fieldSection(state);
  if (ImGui::CollapsingHeader("Stats", ImGuiTreeNodeFlags_DefaultOpen)) statsSection(state);
  if (ImGui::CollapsingHeader("Settings file")) settingsFileSection(state);
  ImGui::TextDisabled("F1: help");
  ImGui::PopItemWidth();
  ImGui::End();
}

void drawHelp(ViewerState& state, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2((width - kPanelWidth) * 0.5f, height * 0.5f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::Begin("help", &state.showHelp, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("Mouse over the image:");
  ImGui::BulletText("left drag: orbit");
  ImGui::BulletText("right drag or shift + left drag: pan");
  ImGui::BulletText("wheel: zoom");
  ImGui::Text("Keys:");
  ImGui::BulletText("F1 or H: this help");
  ImGui::BulletText("Tab: show or hide the panel");
  ImGui::BulletText("R: reset the view");
  ImGui::BulletText("[ and ]: subpixel level down, up");
  ImGui::BulletText("P: progressive frames on or off");
  ImGui::BulletText("F11: the image and its settings (pbvr-render --settings renders it)");
  ImGui::BulletText("F12: screenshot (PNG)");
  if (state.coupled) ImGui::BulletText("Space: pause or resume the solver; N: single step");
  ImGui::BulletText("Escape or Ctrl+Q: quit");
  ImGui::End();
}

}  // namespace pbvr::gui
