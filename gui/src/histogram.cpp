// pbvr-view: the field's histogram.
#include "pbvr_gui/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace pbvr::gui {

std::vector<float> Histogram::heights() const {
  std::vector<float> out(counts.size(), 0.0f);
  const std::uint64_t peak = counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
  if (peak == 0) return out;
  const double scale = 1.0 / std::log1p(static_cast<double>(peak));
  for (std::size_t i = 0; i < counts.size(); ++i)
    out[i] = static_cast<float>(std::log1p(static_cast<double>(counts[i])) * scale);
  return out;
}

Histogram computeHistogram(std::span<const float> values, float min, float max, int bins) {
  Histogram histogram;
  histogram.min = min;
  histogram.max = max;
  histogram.counts.assign(static_cast<std::size_t>(std::max(bins, 1)), 0);
  const double width = static_cast<double>(max) - static_cast<double>(min);
  const auto last = static_cast<std::int64_t>(histogram.counts.size()) - 1;
  for (const float value : values) {
    if (!(value >= min && value <= max) || !(width > 0.0)) {
      ++histogram.outside;
      continue;
    }
    const auto bin = static_cast<std::int64_t>((value - static_cast<double>(min)) / width *
                                               static_cast<double>(last + 1));
    ++histogram.counts[static_cast<std::size_t>(std::min(bin, last))];
  }
  return histogram;
}

}  // namespace pbvr::gui
