// pbvr reference: the renderer's double-precision result, for tests.
//
// renderReference (pbvr/reference.hpp) rounds these pixels to float; tests
// compare the double pixels with closed forms to 1e-9, below float resolution.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "pbvr/reference.hpp"

namespace pbvr::detail {

struct ReferencePixels {
  int width = 0, height = 0;
  std::vector<std::array<double, 4>> rgba;  // row-major, row 0 at the top
};

/// renderReference without the rounding to float.
ReferencePixels renderReferencePixels(const Scene& scene, const TransferFunction& tf,
                                      const Camera& camera, const RenderSettings& settings,
                                      const ReferenceSettings& reference, ReferenceStats* stats);

/// Continuous pixel coordinates (u, v) of ray `stratum` (0 .. n^2 - 1, row-major
/// within the pixel) of pixel (x, y): stratum (stratum % n, stratum / n) of the
/// pixel's n x n grid, jittered by a hash of (seed, pixel, stratum).
std::array<double, 2> referenceRayPosition(std::uint64_t seed, int width, int x, int y,
                                           int raysPerSide, int stratum);

}  // namespace pbvr::detail
