// pbvr reference: the camera in double precision, as rays through continuous
// pixel coordinates.
//
// Same conventions as makeProjection (frame_plan.cpp), at pixel rather than
// subpixel resolution: pixel (i, j) covers u in [i, i+1), v in [j, j+1), row 0
// at the top; a point at view depth z projects to
// u = W/2 + f * x_right / z, v = H/2 - f * y_up / z (perspective, f = (H/2) / tan(fov/2))
// or u = W/2 + f * x_right, v = H/2 - f * y_up (orthographic, f = H / orthoHeight).
#pragma once

#include <cmath>
#include <numbers>

#include "pbvr/camera.hpp"
#include "reference/tet_intersect.hpp"

namespace pbvr::detail {

struct ViewRay {
  Point3 origin;
  Point3 direction;  // unit
  double cosTheta;   // between the ray and the view direction
  double tNear, tFar;
};

struct ViewRays {
  Point3 eye, forward, right, up;
  bool orthographic = false;
  double focal = 1.0;  // pixels per world unit (at depth 1 for perspective)
  double centerX = 0.0, centerY = 0.0;
  double nearPlane = 0.0, farPlane = 0.0;

  ViewRays(const Camera& camera, int width, int height) {
    const auto normalize = [](const Point3& v) {
      const double length = std::sqrt(dot3(v, v));
      return Point3{v[0] / length, v[1] / length, v[2] / length};
    };
    eye = camera.eye;
    forward = normalize(sub3(camera.target, camera.eye));
    right = normalize(cross3(forward, camera.up));
    up = cross3(right, forward);
    orthographic = camera.projection == Projection::Orthographic;
    focal = orthographic ? height / camera.orthoHeight
                         : 0.5 * height / std::tan(camera.fovYDegrees * std::numbers::pi / 360.0);
    centerX = 0.5 * width;
    centerY = 0.5 * height;
    nearPlane = camera.nearPlane;
    farPlane = camera.farPlane;
  }

  double depth(const Point3& p) const { return dot3(sub3(p, eye), forward); }

  /// Pixel coordinates of p; perspective needs depth(p) > 0.
  void project(const Point3& p, double* u, double* v) const {
    const Point3 d = sub3(p, eye);
    const double scale = orthographic ? focal : focal / dot3(d, forward);
    *u = centerX + dot3(d, right) * scale;
    *v = centerY - dot3(d, up) * scale;
  }

  /// The ray through pixel coordinates (u, v), limited to near <= depth <= far.
  ViewRay ray(double u, double v) const {
    const double x = (u - centerX) / focal, y = (v - centerY) / focal;
    ViewRay r;
    if (orthographic) {
      for (int k = 0; k < 3; ++k) {
        r.origin[k] = eye[k] + right[k] * x - up[k] * y;
        r.direction[k] = forward[k];
      }
      r.cosTheta = 1.0;
      r.tNear = nearPlane;
      r.tFar = farPlane;
      return r;
    }
    Point3 d;
    for (int k = 0; k < 3; ++k) d[k] = forward[k] + right[k] * x - up[k] * y;
    const double length = std::sqrt(dot3(d, d));
    r.origin = eye;
    for (int k = 0; k < 3; ++k) r.direction[k] = d[k] / length;
    r.cosTheta = 1.0 / length;
    r.tNear = nearPlane * length;
    r.tFar = farPlane * length;
    return r;
  }
};

}  // namespace pbvr::detail
