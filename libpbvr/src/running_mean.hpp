// pbvr: one frame added to a progressive run's per-pixel sums, as
// ProgressiveRenderer and the MPI DistributedRenderer both add it: one
// function, so that their means have the same bits.
#pragma once

#include <cstddef>
#include <vector>

#include "pbvr/image.hpp"

namespace pbvr::detail {

/// Adds frame number `frames` (1 for the first, which overwrites whatever
/// the buffers hold) of `image` to `sum` (RGBA per pixel) and `m2` (RGB per
/// pixel: Welford's sum of squared deviations, from the means before and
/// after the frame, stable where the mean is large and the noise small);
/// writes the mean into `mean` when it is not null. Returns the sum of m2.
inline double addToRunningMean(const Image& image, int frames, std::vector<double>& sum,
                               std::vector<double>& m2, Image* mean) {
  const bool first = frames == 1;
  const double inverse = 1.0 / frames;
  const double previous = first ? 0.0 : 1.0 / (frames - 1);
  double m2Total = 0.0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const Rgba& p = image.pixels[i];
    double* s = &sum[4 * i];
    double* d = &m2[3 * i];
    const double value[4] = {p.r, p.g, p.b, p.a};
    for (int k = 0; k < 3; ++k) {
      const double before = first ? value[k] : value[k] - s[k] * previous;
      const double after = value[k] - ((first ? 0.0 : s[k]) + value[k]) * inverse;
      d[k] = first ? 0.0 : d[k] + before * after;
      m2Total += d[k];
    }
    // 0.0 + v, not v: what adding to a zeroed sum gives (+0 for -0).
    for (int k = 0; k < 4; ++k) s[k] = (first ? 0.0 : s[k]) + value[k];
    if (mean != nullptr)
      mean->pixels[i] = {static_cast<float>(s[0] * inverse), static_cast<float>(s[1] * inverse),
                         static_cast<float>(s[2] * inverse), static_cast<float>(s[3] * inverse)};
  }
  return m2Total;
}

}  // namespace pbvr::detail
