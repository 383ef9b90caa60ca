// pbvr: the camera.
//
// A look-at camera with perspective (vertical field of view) or orthographic
// projection and near/far planes, in world units. View depth is the distance
// along the viewing direction; particles with depth outside [near, far] or
// outside the image are dropped.
#pragma once

#include <array>

namespace pbvr {

using Vec3 = std::array<double, 3>;

/// Axis-aligned bounding box.
struct Bounds {
  Vec3 min{0.0, 0.0, 0.0};
  Vec3 max{0.0, 0.0, 0.0};
  Vec3 center() const;
  double radius() const;  // half the diagonal
};

enum class Projection { Perspective, Orthographic };

struct Camera {
  Vec3 eye{0.0, 0.0, 1.0};
  Vec3 target{0.0, 0.0, 0.0};
  Vec3 up{0.0, 1.0, 0.0};
  Projection projection = Projection::Perspective;
  double fovYDegrees = 30.0;  // perspective: vertical field of view
  double orthoHeight = 2.0;   // orthographic: world height of the image
  double nearPlane = 0.01;
  double farPlane = 100.0;

  /// Distance from eye to target.
  double distance() const;

  /// Sets near and far so that they enclose the sphere around `bounds` (its
  /// half diagonal, 1% larger) as seen from the eye; near stays positive.
  void fitDepthRange(const Bounds& bounds);

  /// Throws InvalidArgumentError when eye == target, up is parallel to the view
  /// direction, fov is not in (0, 180), orthoHeight <= 0, or not 0 < near < far.
  void validate() const;

  bool operator==(const Camera&) const = default;

  /// A camera on a sphere around `target`: azimuth about +y from +z towards +x,
  /// elevation above the xz-plane, both in degrees; near/far are set to enclose
  /// a sphere of radius `sceneRadius` around target.
  static Camera orbit(const Vec3& target, double distance, double azimuthDegrees,
                      double elevationDegrees, double sceneRadius, double fovYDegrees = 30.0);

  /// The default view: the whole of `bounds` fills the image (with a margin),
  /// seen from the given azimuth/elevation. `aspect` = width / height.
  static Camera frame(const Bounds& bounds, double aspect, double azimuthDegrees = 0.0,
                      double elevationDegrees = 0.0, double fovYDegrees = 30.0,
                      Projection projection = Projection::Perspective);
};

}  // namespace pbvr
