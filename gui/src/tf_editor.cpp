// pbvr-view: the opacity curve's editing operations and TF files.
#include "pbvr_gui/tf_editor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "pbvr/error.hpp"

namespace pbvr::gui {

using tools::OpacityPoint;
using tools::TfDesign;

int pickPoint(const TfDesign& design, float t, float alpha, float toleranceT,
              float toleranceAlpha) {
  int best = -1;
  float bestDistance = 2.0f;  // in tolerance units: > 1 is outside
  for (std::size_t i = 0; i < design.opacity.size(); ++i) {
    const float dt = (design.opacity[i].t - t) / toleranceT;
    const float da = (design.opacity[i].alpha - alpha) / toleranceAlpha;
    const float distance = std::max(std::abs(dt), std::abs(da));
    if (distance <= 1.0f && distance < bestDistance) {
      best = static_cast<int>(i);
      bestDistance = distance;
    }
  }
  return best;
}

int addPoint(TfDesign& design, float t, float alpha) {
  const OpacityPoint point{std::clamp(t, 0.0f, 1.0f), std::clamp(alpha, 0.0f, 1.0f)};
  const auto at = std::upper_bound(design.opacity.begin(), design.opacity.end(), point.t,
                                   [](float value, const OpacityPoint& p) { return value < p.t; });
  // The index before inserting: the insertion may move the vector's storage.
  const auto index = at - design.opacity.begin();
  design.opacity.insert(at, point);
  return static_cast<int>(index);
}

bool movePoint(TfDesign& design, int index, float t, float alpha) {
  if (index < 0 || index >= static_cast<int>(design.opacity.size())) return false;
  const float low = index > 0 ? design.opacity[index - 1].t : 0.0f;
  const float high =
      index + 1 < static_cast<int>(design.opacity.size()) ? design.opacity[index + 1].t : 1.0f;
  design.opacity[index] = {std::clamp(t, low, high), std::clamp(alpha, 0.0f, 1.0f)};
  return true;
}

bool removePoint(TfDesign& design, int index) {
  if (index < 0 || index >= static_cast<int>(design.opacity.size()) || design.opacity.size() < 2)
    return false;
  design.opacity.erase(design.opacity.begin() + index);
  return true;
}

namespace {

// Keeps the points of alpha[first..last] that a straight line from first to
// last misses by more than `tolerance`, recursively.
void simplify(const std::vector<float>& alpha, std::size_t first, std::size_t last, float tolerance,
              std::vector<std::size_t>& keep) {
  if (last <= first + 1) return;
  float worst = 0.0f;
  std::size_t worstIndex = first;
  for (std::size_t i = first + 1; i < last; ++i) {
    const float w = static_cast<float>(i - first) / static_cast<float>(last - first);
    const float line = alpha[first] + w * (alpha[last] - alpha[first]);
    if (std::abs(alpha[i] - line) > worst) {
      worst = std::abs(alpha[i] - line);
      worstIndex = i;
    }
  }
  if (worst <= tolerance) return;
  simplify(alpha, first, worstIndex, tolerance, keep);
  keep.push_back(worstIndex);
  simplify(alpha, worstIndex, last, tolerance, keep);
}

}  // namespace

TfDesign designFromTable(const TransferFunction& tf, float tolerance) {
  const std::vector<Rgba>& table = tf.table();
  TfDesign design;
  design.colorMap = TfDesign::kCustom;
  design.tableSize = static_cast<int>(table.size());
  std::vector<float> alpha;
  for (const Rgba& entry : table) {
    design.colors.push_back({entry.r, entry.g, entry.b});
    alpha.push_back(entry.a);
  }
  std::vector<std::size_t> keep{0};
  simplify(alpha, 0, alpha.size() - 1, tolerance, keep);
  keep.push_back(alpha.size() - 1);
  design.opacity.clear();
  const float last = static_cast<float>(alpha.size() - 1);
  for (const std::size_t i : keep)
    design.opacity.push_back({static_cast<float>(i) / last, alpha[i]});
  return design;
}

LoadedTf loadTfFile(const std::string& path) {
  const TransferFunction tf = TransferFunction::load(path);
  LoadedTf loaded{designFromTable(tf), std::nullopt};
  if (tf.hasExplicitRange()) loaded.range = std::pair{tf.rangeMin(), tf.rangeMax()};
  return loaded;
}

std::string tfFileText(const TfDesign& design,
                       const std::optional<std::pair<float, float>>& range) {
  // Every entry as a control point: sampled at the same t, the file's table
  // is the design's. %.9g keeps each float exactly.
  const TransferFunction tf = tools::buildTransferFunction(design, 0.0f, 1.0f);
  std::string text = "# pbvr-view transfer function: colour map " + design.colorMap + ", " +
                     std::to_string(design.opacity.size()) + " opacity points\n";
  char line[160];
  if (range) {
    std::snprintf(line, sizeof line, "range %.9g %.9g\n", range->first, range->second);
    text += line;
  }
  text += "size " + std::to_string(tf.table().size()) + "\n";
  const auto last = static_cast<float>(tf.table().size() - 1);
  for (std::size_t i = 0; i < tf.table().size(); ++i) {
    const Rgba& c = tf.table()[i];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g %.9g\n", static_cast<float>(i) / last,
                  c.r, c.g, c.b, c.a);
    text += line;
  }
  return text;
}

void saveTfFile(const std::string& path, const TfDesign& design,
                const std::optional<std::pair<float, float>>& range) {
  const std::string text = tfFileText(design, range);
  std::ofstream file(path, std::ios::binary);
  file << text;
  if (!file.flush()) throw FileError("cannot write the transfer function file '" + path + "'");
}

}  // namespace pbvr::gui
