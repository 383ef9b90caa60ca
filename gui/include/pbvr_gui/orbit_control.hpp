// pbvr-view: mouse orbit, pan and zoom as changes of an orbit view (the
// camera pbvr-render's --azimuth, --elevation, --distance and --target
// place), so that a view moved by hand is saved as those options' values.
#pragma once

#include "pbvr/camera.hpp"
#include "view_settings.hpp"

namespace pbvr::gui {

/// Degrees of azimuth and elevation per pixel of mouse motion.
inline constexpr double kOrbitDegreesPerPixel = 0.4;
/// Elevation stays within +-this: at 90 the view direction meets the up axis.
inline constexpr double kMaxElevation = 89.0;

/// Dragging right turns the mesh right (azimuth falls), dragging up tilts its
/// top towards the viewer (elevation falls); elevation is clamped, azimuth
/// wrapped into (-180, 180].
void orbit(tools::OrbitView& view, double dxPixels, double dyPixels);

/// Moves the target with the mouse: a point at the target's depth follows
/// the cursor. `viewportHeight` in pixels. A view still framing the mesh
/// (no distance or target) takes the framing distance and centre first.
void pan(tools::OrbitView& view, const Bounds& bounds, double aspect, double dxPixels,
         double dyPixels, int viewportHeight);

/// Wheel steps: each one moves the eye 10% closer (positive) or farther;
/// the distance stays within [1e-3, 1e3] times the framing distance.
void zoom(tools::OrbitView& view, const Bounds& bounds, double aspect, double steps);

/// Back to the framing view seen from the front.
void resetView(tools::OrbitView& view);

}  // namespace pbvr::gui
