// pbvr-render: the camera the command line asks for.
#include "camera_input.hpp"

#include <cmath>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr::cli {
namespace {

double length(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

Vec3 difference(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

Camera buildCamera(const Options& options, const Bounds& bounds) {
  const double aspect =
      static_cast<double>(options.settings.width) / static_cast<double>(options.settings.height);
  const Camera framed =
      Camera::frame(bounds, aspect, options.azimuthDegrees, options.elevationDegrees,
                    options.fovYDegrees, options.projection);
  Camera camera = framed;
  if (options.eye) {
    camera.eye = *options.eye;
    camera.target = options.target.value_or(bounds.center());
    camera.up = options.up.value_or(Vec3{0.0, 1.0, 0.0});
    camera.fitDepthRange(bounds);
  } else if (options.distance || options.target) {
    const Vec3 target = options.target.value_or(bounds.center());
    const double distance = options.distance.value_or(framed.distance());
    const double sceneRadius = length(difference(target, bounds.center())) + bounds.radius();
    camera = Camera::orbit(target, distance, options.azimuthDegrees, options.elevationDegrees,
                           sceneRadius, options.fovYDegrees);
    camera.projection = framed.projection;
    camera.orthoHeight = framed.orthoHeight;
  }
  if (options.nearPlane) camera.nearPlane = *options.nearPlane;
  if (options.farPlane) camera.farPlane = *options.farPlane;
  camera.validate();
  return camera;
}

}  // namespace

Camera makeCamera(const Options& options, const Bounds& bounds) {
  try {
    return buildCamera(options, bounds);
  } catch (const InvalidArgumentError& error) {
    throw UsageError(std::string("bad camera: ") + error.what());
  }
}

}  // namespace pbvr::cli
