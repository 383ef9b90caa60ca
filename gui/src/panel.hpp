// pbvr-view: the ImGui panel (rendering settings, field and range, the TF
// editor, live stats, settings files, coupled-mode controls) and the help panel.
#pragma once

#include "viewer_state.hpp"

namespace pbvr::gui {

inline constexpr float kPanelWidth = 380.0f;

/// The panel along the window's right edge (`width` x `height` pixels).
void drawPanel(ViewerState& state, float width, float height);
/// The key and mouse help, centred over the image.
void drawHelp(ViewerState& state, float width, float height);
/// The TF editor: opacity points over the field's histogram, the colour map
/// beneath (tf_widget.cpp).
void drawTfEditor(ViewerState& state);

}  // namespace pbvr::gui
