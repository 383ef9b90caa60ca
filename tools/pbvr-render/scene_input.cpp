// pbvr-render: resolving the TF, field, range and unit distance.
#include "scene_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <system_error>
#include <utility>

#include "pbvr/error.hpp"
#include "tf_design.hpp"

namespace pbvr::cli {

TransferFunction loadTransferFunction(const Options& options) {
  if (options.tfDesign) return tools::buildTransferFunction(*options.tfDesign, 0.0f, 1.0f);
  const auto& presets = TransferFunction::presetNames();
  if (std::find(presets.begin(), presets.end(), options.transferFunction) != presets.end())
    return TransferFunction::preset(options.transferFunction, options.maxOpacity);
  std::error_code error;
  if (!std::filesystem::is_regular_file(options.transferFunction, error)) {
    std::string names;
    for (const std::string& name : presets) names += (names.empty() ? "" : ", ") + name;
    throw UsageError("--tf '" + options.transferFunction +
                     "' is neither a file nor a preset (presets: " + names + ")");
  }
  if (options.maxOpacitySet)
    throw UsageError("--opacity applies to presets; a TF file sets its own opacities");
  return TransferFunction::load(options.transferFunction);
}

std::string chooseField(const Options& options, const TetMesh& mesh) {
  if (mesh.fields.empty()) throw InvalidMeshError(options.meshPath + " has no point field");
  if (options.fieldName.empty()) return mesh.fields.front().name;
  std::string names;
  for (const TetMesh::Field& field : mesh.fields) {
    if (field.name == options.fieldName) return field.name;
    names += (names.empty() ? "" : ", ") + field.name;
  }
  throw UsageError("--field '" + options.fieldName + "' is not in " + options.meshPath +
                   " (fields: " + names + ")");
}

void setRange(TransferFunction& tf, const Options& options, const Scene& scene) {
  auto [low, high] = options.range           ? *options.range
                     : tf.hasExplicitRange() ? std::pair{tf.rangeMin(), tf.rangeMax()}
                                             : std::pair{scene.scalarMin(), scene.scalarMax()};
  // A constant field still renders: the TF needs min < max, so widen a little.
  if (low == high) {
    const float halfWidth = std::max(std::abs(low) * 1e-3f, 1e-6f);
    low -= halfWidth;
    high += halfWidth;
  }
  tf.setRange(low, high);
}

double unitDistanceOfMesh(const Scene& scene) {
  const Bounds& b = scene.bounds();
  const double diagonal = std::hypot(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
  return diagonal / std::cbrt(static_cast<double>(std::max<std::int64_t>(scene.cellCount(), 1)));
}

}  // namespace pbvr::cli
