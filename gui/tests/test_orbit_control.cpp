// Mouse orbit, pan and zoom, and the camera they give (pbvr-render's).
#include <gtest/gtest.h>

#include <cmath>

#include "pbvr_gui/orbit_control.hpp"

namespace pbvr::gui {
namespace {

const Bounds kBox{{-1.0, -2.0, -0.5}, {3.0, 2.0, 0.5}};
constexpr double kAspect = 1.5;

double distanceBetween(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

TEST(OrbitControl, DraggingTurnsAzimuthAndElevationAndClampsTheElevation) {
  tools::OrbitView view;
  orbit(view, 10.0, -5.0);
  EXPECT_DOUBLE_EQ(view.azimuthDegrees, -10.0 * kOrbitDegreesPerPixel);
  EXPECT_DOUBLE_EQ(view.elevationDegrees, 5.0 * kOrbitDegreesPerPixel);
  orbit(view, 0.0, -1e6);
  EXPECT_DOUBLE_EQ(view.elevationDegrees, kMaxElevation);
  EXPECT_FALSE(view.distance);  // orbiting keeps the framing view
}

TEST(OrbitControl, AzimuthWrapsIntoOneTurn) {
  tools::OrbitView view;
  view.azimuthDegrees = 170.0;
  orbit(view, -50.0 / kOrbitDegreesPerPixel, 0.0);  // +50 degrees
  EXPECT_NEAR(view.azimuthDegrees, -140.0, 1e-9);
}

TEST(OrbitControl, AFramingViewIsPbvrRendersDefaultCamera) {
  tools::OrbitView view;
  view.azimuthDegrees = 30.0;
  view.elevationDegrees = 20.0;
  EXPECT_EQ(tools::orbitCamera(view, kBox, kAspect), Camera::frame(kBox, kAspect, 30.0, 20.0));
}

TEST(OrbitControl, PanMovesTheTargetAcrossTheViewAtTheSameDistance) {
  tools::OrbitView view;
  const Camera before = tools::orbitCamera(view, kBox, kAspect);
  pan(view, kBox, kAspect, 100.0, 0.0, 600);
  ASSERT_TRUE(view.distance && view.target);
  EXPECT_DOUBLE_EQ(*view.distance, before.distance());
  const Camera after = tools::orbitCamera(view, kBox, kAspect);
  // Seen from +z, dragging right moves the target left (-x): the mesh follows the cursor.
  EXPECT_LT((*view.target)[0], kBox.center()[0]);
  EXPECT_NEAR((*view.target)[1], kBox.center()[1], 1e-12);
  EXPECT_NEAR((*view.target)[2], kBox.center()[2], 1e-12);
  EXPECT_NEAR(after.distance(), before.distance(), 1e-9);
  // 100 of 600 pixels: a sixth of the view's height at the target's depth.
  const double height = 2.0 * before.distance() * std::tan(15.0 * M_PI / 180.0);
  EXPECT_NEAR(distanceBetween(*view.target, kBox.center()), height / 6.0, 1e-9);
}

TEST(OrbitControl, ZoomScalesTheDistanceAndStaysWithinLimits) {
  tools::OrbitView view;
  const double framing = tools::orbitCamera(view, kBox, kAspect).distance();
  zoom(view, kBox, kAspect, 2.0);
  EXPECT_NEAR(*view.distance, framing * 0.81, 1e-9);
  zoom(view, kBox, kAspect, -1e4);
  EXPECT_NEAR(*view.distance, framing * 1e3, 1e-6);
  const Camera far = tools::orbitCamera(view, kBox, kAspect);
  EXPECT_NO_THROW(far.validate());
  EXPECT_GT(far.farPlane, far.distance());  // the mesh stays inside the depth range
}

TEST(OrbitControl, ResetReturnsToTheFramingView) {
  tools::OrbitView view;
  orbit(view, 40.0, 40.0);
  zoom(view, kBox, kAspect, 3.0);
  resetView(view);
  EXPECT_EQ(view, tools::OrbitView{});
}

}  // namespace
}  // namespace pbvr::gui
