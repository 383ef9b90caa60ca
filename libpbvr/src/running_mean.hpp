// pbvr: one frame added to a progressive run's per-pixel sums, as
// ProgressiveRenderer and the MPI DistributedRenderer both add it: one
// function, so that their means have the same bits.
#pragma once

#include <cstddef>
#include <vector>

#include "pbvr/image.hpp"

namespace pbvr::detail {

/// Adds frame number `frames` of one pixel, `p`, to its sums `s` (RGBA) and
/// squared deviations `d` (RGB: Welford's, from the means before and after
/// the frame, stable where the mean is large and the noise small); returns
/// the pixel's mean. Frame 1 overwrites whatever `s` and `d` hold.
inline Rgba addPixelToRunningMean(const Rgba& p, int frames, double* s, double* d) {
  const bool first = frames == 1;
  const double inverse = 1.0 / frames;
  const double previous = first ? 0.0 : 1.0 / (frames - 1);
  const double value[4] = {p.r, p.g, p.b, p.a};
  for (int k = 0; k < 3; ++k) {
    const double before = first ? value[k] : value[k] - s[k] * previous;
    const double after = value[k] - ((first ? 0.0 : s[k]) + value[k]) * inverse;
    d[k] = first ? 0.0 : d[k] + before * after;
  }
  // 0.0 + v, not v: what adding to a zeroed sum gives (+0 for -0).
  for (int k = 0; k < 4; ++k) s[k] = (first ? 0.0 : s[k]) + value[k];
  return {static_cast<float>(s[0] * inverse), static_cast<float>(s[1] * inverse),
          static_cast<float>(s[2] * inverse), static_cast<float>(s[3] * inverse)};
}

/// Adds frame number `frames` (1 for the first) of `image` to `sum` (RGBA
/// per pixel) and `m2` (RGB per pixel), as addPixelToRunningMean; writes the
/// mean into `mean` when it is not null. Returns the sum of m2.
inline double addToRunningMean(const Image& image, int frames, std::vector<double>& sum,
                               std::vector<double>& m2, Image* mean) {
  double m2Total = 0.0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    double* d = &m2[3 * i];
    const Rgba average = addPixelToRunningMean(image.pixels[i], frames, &sum[4 * i], d);
    m2Total += d[0];
    m2Total += d[1];
    m2Total += d[2];
    if (mean != nullptr) mean->pixels[i] = average;
  }
  return m2Total;
}

}  // namespace pbvr::detail
