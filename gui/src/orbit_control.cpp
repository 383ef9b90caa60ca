// pbvr-view: orbit, pan and zoom.
#include "pbvr_gui/orbit_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pbvr::gui {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3 normalized(const Vec3& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Pan and zoom need concrete numbers: a framing view gets those of its frame.
void makeExplicit(tools::OrbitView& view, const Bounds& bounds, double aspect) {
  if (view.distance && view.target) return;
  const Camera framed = tools::orbitCamera(view, bounds, aspect);
  if (!view.target) view.target = bounds.center();
  if (!view.distance) view.distance = framed.distance();
}

double framingDistance(const tools::OrbitView& view, const Bounds& bounds, double aspect) {
  tools::OrbitView framing = view;
  framing.distance.reset();
  framing.target.reset();
  return tools::orbitCamera(framing, bounds, aspect).distance();
}

}  // namespace

void orbit(tools::OrbitView& view, double dxPixels, double dyPixels) {
  double azimuth = view.azimuthDegrees - dxPixels * kOrbitDegreesPerPixel;
  azimuth = std::remainder(azimuth, 360.0);
  if (azimuth <= -180.0) azimuth += 360.0;
  view.azimuthDegrees = azimuth;
  view.elevationDegrees = std::clamp(view.elevationDegrees - dyPixels * kOrbitDegreesPerPixel,
                                     -kMaxElevation, kMaxElevation);
}

void pan(tools::OrbitView& view, const Bounds& bounds, double aspect, double dxPixels,
         double dyPixels, int viewportHeight) {
  makeExplicit(view, bounds, aspect);
  const Camera camera = tools::orbitCamera(view, bounds, aspect);
  const Vec3 forward = normalized(sub(camera.target, camera.eye));
  const Vec3 right = normalized(cross(forward, camera.up));
  const Vec3 up = cross(right, forward);
  // World units per pixel at the target's depth.
  const double halfHeight = *view.distance * std::tan(view.fovYDegrees * std::numbers::pi / 360.0);
  const double scale = 2.0 * halfHeight / std::max(viewportHeight, 1);
  Vec3& target = *view.target;
  for (int i = 0; i < 3; ++i) target[i] += (-dxPixels * right[i] + dyPixels * up[i]) * scale;
}

void zoom(tools::OrbitView& view, const Bounds& bounds, double aspect, double steps) {
  makeExplicit(view, bounds, aspect);
  const double framing = framingDistance(view, bounds, aspect);
  *view.distance = std::clamp(*view.distance * std::pow(0.9, steps), 1e-3 * framing, 1e3 * framing);
}

void resetView(tools::OrbitView& view) {
  view.azimuthDegrees = 0.0;
  view.elevationDegrees = 0.0;
  view.distance.reset();
  view.target.reset();
}

}  // namespace pbvr::gui
