// pbvr-view: the field's histogram, drawn under the TF editor's curve.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace pbvr::gui {

struct Histogram {
  float min = 0.0f, max = 1.0f;
  std::vector<std::uint64_t> counts;  // bins of equal width over [min, max]
  std::uint64_t outside = 0;          // values outside [min, max] or NaN
  /// Each bin's log(1 + count) over the largest: the few bins of a peak
  /// would flatten a linear scale.
  std::vector<float> heights() const;
};

/// `bins` >= 1 over [min, max] (max > min; the last bin includes max).
Histogram computeHistogram(std::span<const float> values, float min, float max, int bins);

}  // namespace pbvr::gui
