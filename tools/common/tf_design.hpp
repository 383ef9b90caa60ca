// A transfer function as the viewer edits it and its settings file stores it:
// a colour map (a preset, or a table of colours read from a TF file) and an
// opacity curve through control points. pbvr-view and pbvr-render (--settings)
// both turn it into the same TransferFunction table, so a TF tuned by hand
// renders the same from the command line.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pbvr/transfer_function.hpp"

namespace pbvr::tools {

struct OpacityPoint {
  float t = 0.0f;      // position along the scalar range, [0, 1]
  float alpha = 0.0f;  // opacity, [0, 1]
  bool operator==(const OpacityPoint&) const = default;
};

struct TfDesign {
  /// The name of the colour map used for "custom" colours.
  static constexpr const char* kCustom = "custom";

  /// A TransferFunction preset name, or kCustom (then `colors` holds it).
  std::string colorMap = "rainbow";
  /// kCustom: RGB spread evenly over [0, 1], at least 2 entries.
  std::vector<std::array<float, 3>> colors;
  /// Sorted by t; at least one. Piecewise linear, constant beyond the ends.
  std::vector<OpacityPoint> opacity{{0.0f, 0.0f}, {1.0f, 1.0f}};
  int tableSize = TransferFunction::kDefaultTableSize;

  /// Throws InvalidArgumentError naming what is wrong: an unknown colour map,
  /// a custom map with fewer than 2 colours, an empty or unsorted curve, a
  /// value outside [0, 1], a table size outside 2..65536.
  void validate() const;
  /// The curve's opacity at t (clamped to [0, 1]).
  float opacityAt(float t) const;
  /// The colour map's RGB at t.
  std::array<float, 3> colorAt(float t) const;

  bool operator==(const TfDesign&) const = default;
};

/// The table of `tableSize` entries at t = i / (size - 1) over [rangeMin,
/// rangeMax]. Validates the design first.
TransferFunction buildTransferFunction(const TfDesign& design, float rangeMin, float rangeMax);

}  // namespace pbvr::tools
