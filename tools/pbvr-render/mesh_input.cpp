// pbvr-render: the mesh file in, and --info.
#include "mesh_input.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "pbvr/io.hpp"

namespace pbvr::cli {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string rangeText(const std::pair<double, double>& range) {
  return number(range.first) + " .. " + number(range.second);
}

void appendArrays(std::string& text, const char* title, const std::vector<ArraySummary>& arrays) {
  text += title;
  text += arrays.empty() ? " none\n" : "\n";
  for (const ArraySummary& array : arrays) {
    text += "  " + array.name + " (" + array.valueType + ", " + std::to_string(array.components) +
            (array.components == 1 ? " component" : " components") + "): ";
    if (array.components == 1) {
      text += rangeText(array.ranges.front()) + "\n";
      continue;
    }
    text += "magnitude " + rangeText(array.ranges.back());
    for (int c = 0; c < array.components; ++c)
      text += "; " + std::to_string(c) + ": " + rangeText(array.ranges[c]);
    text += "\n";
  }
}

MeshSummary summarizeCoreMesh(const Options& options) {
  const TetMesh mesh = readMesh(options.meshPath);
  const MeshCheck check = validateMesh(mesh.view());
  MeshSummary summary;
  summary.path = options.meshPath;
  summary.points = mesh.pointCount();
  summary.cellsByType = {{"Tetra", mesh.cellCount()}};
  summary.tets = mesh.cellCount();
  summary.degenerateTets = check.degenerateCells;
  for (const TetMesh::Field& field : mesh.fields) {
    ArraySummary array{field.name, "double", 1, {}};
    auto [low, high] = std::minmax_element(field.values.begin(), field.values.end());
    array.ranges.push_back(field.values.empty() ? std::pair{0.0, 0.0} : std::pair{*low, *high});
    summary.pointArrays.push_back(std::move(array));
  }
  return summary;
}

}  // namespace

TetMesh loadMesh(const Options& options) {
  if (readsWithVtk(options.meshPath)) return loadVtkMesh(options);
  return readMesh(options.meshPath);
}

std::string meshInfo(const Options& options) {
  return formatSummary(readsWithVtk(options.meshPath) ? summarizeVtkMesh(options)
                                                      : summarizeCoreMesh(options));
}

std::string formatSummary(const MeshSummary& summary) {
  std::string text = summary.path + "\n";
  text += "points: " + std::to_string(summary.points) + "\n";
  std::int64_t cells = 0;
  std::string byType;
  for (const auto& [type, count] : summary.cellsByType) {
    cells += count;
    byType += (byType.empty() ? "" : ", ") + type + " " + std::to_string(count);
  }
  text += "cells: " + std::to_string(cells) + " (" + byType + ")\n";
  const std::int64_t ignored =
      summary.ignored0D + summary.ignored1D + summary.ignored2D + summary.ignoredOther;
  if (ignored > 0) {
    text += "ignored cells: " + std::to_string(summary.ignored0D) + " 0D, " +
            std::to_string(summary.ignored1D) + " 1D, " + std::to_string(summary.ignored2D) +
            " 2D, " + std::to_string(summary.ignoredOther) + " 3D without a split\n";
  }
  text += "tets: " + std::to_string(summary.tets) + " (" + std::to_string(summary.degenerateTets) +
          " degenerate";
  if (summary.collapsedSkipped > 0)
    text += ", " + std::to_string(summary.collapsedSkipped) + " of collapsed cells left out";
  text += ")\n";
  appendArrays(text, "point arrays:", summary.pointArrays);
  appendArrays(text, "cell arrays:", summary.cellArrays);
  return text;
}

}  // namespace pbvr::cli
