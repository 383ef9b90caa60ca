// pbvr-view: the TF editor widget. The opacity curve is drawn over the
// field's histogram (log heights, over the TF's range) with the colour map
// as a strip beneath; the editing itself is tf_editor.cpp's.
#include <imgui.h>

#include <algorithm>

#include "panel.hpp"
#include "pbvr_gui/tf_editor.hpp"

namespace pbvr::gui {
namespace {

constexpr float kCurveHeight = 140.0f;
constexpr float kStripHeight = 14.0f;
constexpr float kPickPixels = 8.0f;

ImU32 colorOf(const std::array<float, 3>& rgb, float alpha = 1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(rgb[0], rgb[1], rgb[2], alpha));
}

}  // namespace

void drawTfEditor(ViewerState& state) {
  tools::TfDesign& tf = state.view.tf;
  const float width = ImGui::GetContentRegionAvail().x;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("tf-curve", ImVec2(width, kCurveHeight),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  state.tfCanvas = {origin.x, origin.y, width, kCurveHeight};
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const float t = (mouse.x - origin.x) / width;
  const float alpha = 1.0f - (mouse.y - origin.y) / kCurveHeight;
  const float tolT = kPickPixels / width, tolA = kPickPixels / kCurveHeight;

  if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
    state.draggedPoint = pickPoint(tf, t, alpha, tolT, tolA);
    if (state.draggedPoint < 0) state.draggedPoint = addPoint(tf, t, alpha);
  }
  if (state.draggedPoint >= 0) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left))
      movePoint(tf, state.draggedPoint, t, alpha);
    else
      state.draggedPoint = -1;
  }
  if (ImGui::IsItemClicked(ImGuiMouseButton_Right))
    removePoint(tf, pickPoint(tf, t, alpha, tolT, tolA));

  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + width, origin.y + kCurveHeight);
  draw->AddRectFilled(origin, end, IM_COL32(25, 25, 30, 255));
  const std::vector<float> heights = state.frame.histogram.heights();
  for (std::size_t i = 0; i < heights.size(); ++i) {
    const float x0 = origin.x + width * static_cast<float>(i) / heights.size();
    const float x1 = origin.x + width * static_cast<float>(i + 1) / heights.size();
    draw->AddRectFilled(ImVec2(x0, end.y - heights[i] * kCurveHeight), ImVec2(x1, end.y),
                        IM_COL32(90, 90, 110, 255));
  }
  const auto at = [&](const tools::OpacityPoint& p) {
    return ImVec2(origin.x + p.t * width, origin.y + (1.0f - p.alpha) * kCurveHeight);
  };
  // The curve is constant beyond its end points.
  std::vector<ImVec2> line{ImVec2(origin.x, at(tf.opacity.front()).y)};
  for (const tools::OpacityPoint& p : tf.opacity) line.push_back(at(p));
  line.push_back(ImVec2(end.x, at(tf.opacity.back()).y));
  draw->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(255, 255, 255, 255), 0,
                    2.0f);
  for (std::size_t i = 0; i < tf.opacity.size(); ++i) {
    const bool active = static_cast<int>(i) == state.draggedPoint;
    draw->AddCircleFilled(at(tf.opacity[i]), active ? 6.0f : 4.5f,
                          active ? IM_COL32(255, 200, 0, 255) : IM_COL32(255, 255, 255, 255));
  }
  draw->AddRect(origin, end, IM_COL32(120, 120, 130, 255));

  const ImVec2 strip = ImGui::GetCursorScreenPos();
  constexpr int kSegments = 64;
  for (int i = 0; i < kSegments; ++i) {
    const float t0 = static_cast<float>(i) / kSegments, t1 = static_cast<float>(i + 1) / kSegments;
    draw->AddRectFilledMultiColor(ImVec2(strip.x + t0 * width, strip.y),
                                  ImVec2(strip.x + t1 * width, strip.y + kStripHeight),
                                  colorOf(tf.colorAt(t0)), colorOf(tf.colorAt(t1)),
                                  colorOf(tf.colorAt(t1)), colorOf(tf.colorAt(t0)));
  }
  ImGui::Dummy(ImVec2(width, kStripHeight));
}

}  // namespace pbvr::gui
