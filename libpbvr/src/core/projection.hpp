// pbvr: projection of a world point into the subpixel buffer, for the scalar
// lane (ProjectionView: core/kernel_views.hpp; the arithmetic:
// core/particle_math.inl's projectLanes).
#pragma once

#include <cstdint>

#include "core/hd.hpp"
#include "core/kernel_views.hpp"
#include "core/particle_math.hpp"

namespace pbvr::detail {

struct Projected {
  bool inView;
  std::uint64_t subpixel;  // row * widthSub + column (row 0 at the top)
  float depth;             // view depth, in [near, far]
  int column, row;         // the subpixel's coordinates
};

/// The subpixel's index in the buffer.
PBVR_HD inline std::uint64_t subpixelIndex(const ProjectionView& v, int column, int row) {
  return static_cast<std::uint64_t>(row) * static_cast<std::uint64_t>(v.widthSub) +
         static_cast<std::uint64_t>(column);
}

/// Drops points behind the camera, outside [near, far] and outside the image.
PBVR_HD inline Projected projectPoint(const ProjectionView& v, float x, float y, float z) {
  const ProjectedLanes<float> p = projectLanes(v, x, y, z);
  if (!p.inView) return {false, 0, p.depth, 0, 0};
  return {true, subpixelIndex(v, p.column, p.row), p.depth, p.column, p.row};
}

}  // namespace pbvr::detail
