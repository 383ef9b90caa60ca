// Turning a TF design (colour map + opacity curve) into a table.
#include "tf_design.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr::tools {
namespace {

bool inUnit(float value) {
  return value >= 0.0f && value <= 1.0f;  // false for NaN
}

bool isPreset(const std::string& name) {
  const auto& names = TransferFunction::presetNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Presets are looked up once per name: building one resamples its control points.
const TransferFunction& presetTable(const std::string& name) {
  static const std::vector<TransferFunction> tables = [] {
    std::vector<TransferFunction> all;
    for (const std::string& preset : TransferFunction::presetNames())
      all.push_back(TransferFunction::preset(preset));
    return all;
  }();
  const auto& names = TransferFunction::presetNames();
  return tables[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) -
                                         names.begin())];
}

}  // namespace

void TfDesign::validate() const {
  if (colorMap == kCustom) {
    if (colors.size() < 2)
      throw InvalidArgumentError("a custom colour map needs at least 2 colours");
    for (const auto& rgb : colors) {
      if (!inUnit(rgb[0]) || !inUnit(rgb[1]) || !inUnit(rgb[2]))
        throw InvalidArgumentError("a custom colour is outside [0, 1]");
    }
  } else if (!isPreset(colorMap)) {
    std::string names;
    for (const std::string& name : TransferFunction::presetNames())
      names += (names.empty() ? "" : ", ") + name;
    throw InvalidArgumentError("unknown colour map '" + colorMap + "' (presets: " + names +
                               ", or custom)");
  }
  if (opacity.empty()) throw InvalidArgumentError("the opacity curve has no points");
  for (std::size_t i = 0; i < opacity.size(); ++i) {
    if (!inUnit(opacity[i].t) || !inUnit(opacity[i].alpha))
      throw InvalidArgumentError("opacity point " + std::to_string(i) + " is outside [0, 1]");
    if (i > 0 && opacity[i].t < opacity[i - 1].t)
      throw InvalidArgumentError("opacity point " + std::to_string(i) + " is not sorted by t");
  }
  if (tableSize < 2 || tableSize > 65536)
    throw InvalidArgumentError("table size " + std::to_string(tableSize) + " is outside 2..65536");
}

float TfDesign::opacityAt(float t) const {
  if (t <= opacity.front().t) return opacity.front().alpha;
  if (t >= opacity.back().t) return opacity.back().alpha;
  const auto upper =
      std::upper_bound(opacity.begin(), opacity.end(), t,
                       [](float value, const OpacityPoint& p) { return value < p.t; });
  const OpacityPoint& b = *upper;
  const OpacityPoint& a = *(upper - 1);
  const float w = (t - a.t) / (b.t - a.t);  // b.t > a.t: t lies strictly between them
  return a.alpha + w * (b.alpha - a.alpha);
}

std::array<float, 3> TfDesign::colorAt(float t) const {
  if (colorMap != kCustom) {
    const Rgba c = presetTable(colorMap).evaluate(t);
    return {c.r, c.g, c.b};
  }
  const float x = std::clamp(t, 0.0f, 1.0f) * static_cast<float>(colors.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), colors.size() - 2);
  const float w = x - static_cast<float>(i);
  std::array<float, 3> rgb{};
  for (int c = 0; c < 3; ++c) rgb[c] = colors[i][c] + w * (colors[i + 1][c] - colors[i][c]);
  return rgb;
}

TransferFunction buildTransferFunction(const TfDesign& design, float rangeMin, float rangeMax) {
  design.validate();
  std::vector<Rgba> table(static_cast<std::size_t>(design.tableSize));
  for (int i = 0; i < design.tableSize; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(design.tableSize - 1);
    const auto rgb = design.colorAt(t);
    table[i] = {std::clamp(rgb[0], 0.0f, 1.0f), std::clamp(rgb[1], 0.0f, 1.0f),
                std::clamp(rgb[2], 0.0f, 1.0f), std::clamp(design.opacityAt(t), 0.0f, 1.0f)};
  }
  return TransferFunction(std::move(table), rangeMin, rangeMax);
}

}  // namespace pbvr::tools
