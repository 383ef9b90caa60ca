// pbvr-view: editing a TF design's opacity curve (the panel's editor drags
// these points over the field's histogram) and its files in the TF text
// format pbvr-render reads (docs/transfer-function-format.md).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "pbvr/transfer_function.hpp"
#include "tf_design.hpp"

namespace pbvr::gui {

/// The index of the point nearest (t, alpha) within the tolerances (in the
/// same [0, 1] units), or -1.
int pickPoint(const tools::TfDesign& design, float t, float alpha, float toleranceT,
              float toleranceAlpha);
/// Inserts a point where t keeps the curve sorted (after points of equal t);
/// values are clamped to [0, 1]. Returns its index.
int addPoint(tools::TfDesign& design, float t, float alpha);
/// Moves point `index`; t is clamped between its neighbours' so that the
/// order never changes, alpha to [0, 1]. Returns false for a bad index.
bool movePoint(tools::TfDesign& design, int index, float t, float alpha);
/// Removes point `index` unless it is the last one (a curve needs a point).
bool removePoint(tools::TfDesign& design, int index);

/// A TF file's table as a design: its colours as a custom colour map and its
/// opacities as a curve through the fewest points that stay within
/// `tolerance` of them (Ramer-Douglas-Peucker), so a file of a few control
/// points comes back as about those points.
tools::TfDesign designFromTable(const TransferFunction& tf, float tolerance = 1e-3f);

struct LoadedTf {
  tools::TfDesign design;
  /// The file's `range` line, if it has one.
  std::optional<std::pair<float, float>> range;
};
/// Throws FileError (TransferFunction::load's) for a missing or malformed file.
LoadedTf loadTfFile(const std::string& path);

/// The TF file text of the design's table: a `range` line when given, a
/// `size` line and one control point per table entry, so that
/// TransferFunction::load gives the same table.
std::string tfFileText(const tools::TfDesign& design,
                       const std::optional<std::pair<float, float>>& range);
/// Throws FileError when the file cannot be written.
void saveTfFile(const std::string& path, const tools::TfDesign& design,
                const std::optional<std::pair<float, float>>& range);

}  // namespace pbvr::gui
