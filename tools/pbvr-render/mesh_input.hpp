// pbvr-render: reading the mesh (core readers or the VTK adapter) and --info.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "options.hpp"
#include "pbvr/mesh.hpp"

namespace pbvr::cli {

/// The mesh of `options.meshPath` with the field to render. .inp and .pbvm go
/// to the core readers (all their fields); VTK files, when the VTK adapter is
/// built, to the adapter, which converts only the --field selector (default:
/// the first point array, else the first cell array) under --cell-data.
/// Throws UsageError for a --field the file does not have.
TetMesh loadMesh(const Options& options);

/// What --info prints about `options.meshPath`.
std::string meshInfo(const Options& options);

/// One point or cell array of a mesh file.
struct ArraySummary {
  std::string name;
  std::string valueType;
  int components = 1;
  /// Per component, then the magnitude for more than one component.
  std::vector<std::pair<double, double>> ranges;
};

/// Everything --info shows.
struct MeshSummary {
  std::string path;
  std::int64_t points = 0;
  std::vector<std::pair<std::string, std::int64_t>> cellsByType;
  std::int64_t ignored0D = 0, ignored1D = 0, ignored2D = 0, ignoredOther = 0;
  std::int64_t tets = 0, collapsedSkipped = 0, degenerateTets = 0;
  std::vector<ArraySummary> pointArrays, cellArrays;
};

/// The --info text of `summary`.
std::string formatSummary(const MeshSummary& summary);

// The VTK side (vtk_input.cpp; vtk_input_absent.cpp without the adapter).

/// True when this build reads `path` with the VTK adapter.
bool readsWithVtk(const std::string& path);
TetMesh loadVtkMesh(const Options& options);
MeshSummary summarizeVtkMesh(const Options& options);

}  // namespace pbvr::cli
