// pbvr: projection of a world point into the subpixel buffer.
#pragma once

#include <cstdint>

#include "core/hd.hpp"

namespace pbvr::detail {

/// A camera reduced to what the kernels need, in float.
struct ProjectionView {
  float eye[3];
  float right[3], up[3], forward[3];  // orthonormal; forward points into the scene
  float nearPlane, farPlane;
  /// Perspective: subpixels per world unit at depth 1, (H*l / 2) / tan(fov / 2).
  /// Orthographic: subpixels per world unit, H*l / orthoHeight.
  float focal;
  float centerX, centerY;   // W*l / 2, H*l / 2
  int widthSub, heightSub;  // W*l, H*l
  int orthographic;         // 0 or 1
};

struct Projected {
  bool inView;
  std::uint64_t subpixel;  // row * widthSub + column (row 0 at the top)
  float depth;             // view depth, in [near, far]
  int column, row;         // the subpixel's coordinates
};

/// Drops points behind the camera, outside [near, far] and outside the image.
PBVR_HD inline Projected projectPoint(const ProjectionView& v, float x, float y, float z) {
  const float dx = x - v.eye[0], dy = y - v.eye[1], dz = z - v.eye[2];
  const float depth = dx * v.forward[0] + dy * v.forward[1] + dz * v.forward[2];
  Projected out{false, 0, depth, 0, 0};
  if (!(depth >= v.nearPlane && depth <= v.farPlane)) return out;
  const float xe = dx * v.right[0] + dy * v.right[1] + dz * v.right[2];
  const float ye = dx * v.up[0] + dy * v.up[1] + dz * v.up[2];
  const float scale = v.orthographic ? v.focal : v.focal / depth;
  const float sx = v.centerX + xe * scale;
  const float sy = v.centerY - ye * scale;
  if (!(sx >= 0.0f && sy >= 0.0f && sx < static_cast<float>(v.widthSub) &&
        sy < static_cast<float>(v.heightSub)))
    return out;
  const int ix = static_cast<int>(sx), iy = static_cast<int>(sy);
  if (ix >= v.widthSub || iy >= v.heightSub) return out;  // rounding at the far edge
  out.inView = true;
  out.column = ix;
  out.row = iy;
  out.subpixel = static_cast<std::uint64_t>(iy) * static_cast<std::uint64_t>(v.widthSub) +
                 static_cast<std::uint64_t>(ix);
  return out;
}

}  // namespace pbvr::detail
