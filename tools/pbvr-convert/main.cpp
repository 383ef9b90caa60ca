// pbvr-convert: a mesh file to .pbvm or .vtu, through the VTK adapter.
//
// Made to carry VTK files to machines without VTK: pbvr-render reads .pbvm with
// the core library alone.
#include <algorithm>
#include <cctype>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "command_line.hpp"
#include "pbvr/config.hpp"
#include "pbvr/io.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"

namespace {

constexpr std::string_view kHelp =
    "Usage: pbvr-convert IN OUT [--field SEL]... [--cell-data average|constant]\n"
    "\n"
    "Converts a mesh to a pbvr mesh (.pbvm) or VTK XML (.vtu), every 3D cell split\n"
    "into tets as pbvr-render does. IN: .vtu, .pvtu, legacy .vtk, Exodus II\n"
    ".ex2/.exo/.e, or .inp/.pbvm. Exit status: 0 success, 1 run-time error,\n"
    "2 usage error.\n"
    "\n"
    "      --field SEL           a field to convert: a point or cell array, NAME:magnitude,\n"
    "                            NAME:N or NAME:x|y|z of a vector array; repeat for more\n"
    "                            (default: every array, vectors by magnitude)\n"
    "      --cell-data MODE      average: cell arrays become the mean of the cells at each\n"
    "                            point; constant: constant per cell, each tet getting points\n"
    "                            of its own (default: average)\n"
    "  -h, --help                print this help and exit\n"
    "      --version             print the version and exit\n";

using pbvr::tools::UsageError;

struct Options {
  std::string input, output;
  pbvr::vtk::ConvertOptions convert;
  bool help = false, version = false;
};

bool endsWith(std::string_view path, std::string_view suffix) {
  if (path.size() < suffix.size()) return false;
  return std::equal(
      suffix.begin(), suffix.end(), path.end() - suffix.size(),
      [](char lower, char c) { return std::tolower(static_cast<unsigned char>(c)) == lower; });
}

Options parse(int argc, char** argv) {
  Options options;
  pbvr::tools::CommandLine commandLine(/*positionals=*/true);
  commandLine.stopFlag("-h,--help", options.help);
  commandLine.stopFlag("--version", options.version);
  commandLine.option("--field", "", [&options](std::string_view, std::string_view selector) {
    if (selector.empty()) throw UsageError("--field needs a non-empty selector");
    if (!options.convert.fields) options.convert.fields.emplace();
    options.convert.fields->emplace_back(selector);
  });
  commandLine.option("--cell-data", "", [&options](std::string_view, std::string_view mode) {
    if (mode == "average") {
      options.convert.cellData = pbvr::vtk::CellDataMode::AverageToPoints;
    } else if (mode == "constant") {
      options.convert.cellData = pbvr::vtk::CellDataMode::PerCellConstant;
    } else {
      throw UsageError("bad value '" + std::string(mode) +
                       "' for --cell-data: expected average or constant");
    }
  });
  commandLine.parse(argc, argv);
  if (options.help || options.version) return options;
  const std::vector<std::string>& positional = commandLine.positionals();
  if (positional.size() != 2) throw UsageError("expected IN and OUT (see --help)");
  options.input = positional[0];
  options.output = positional[1];
  if (!endsWith(options.output, ".pbvm") && !endsWith(options.output, ".vtu"))
    throw UsageError("OUT must end in .pbvm or .vtu: '" + options.output + "'");
  return options;
}

// The core readers keep every field of .inp/.pbvm; --field then picks by name.
pbvr::TetMesh readCoreMesh(const Options& options) {
  pbvr::TetMesh mesh = pbvr::readMesh(options.input);
  if (!options.convert.fields) return mesh;
  std::vector<pbvr::TetMesh::Field> kept;
  for (const std::string& name : *options.convert.fields) {
    const auto found = std::find_if(mesh.fields.begin(), mesh.fields.end(),
                                    [&](const pbvr::TetMesh::Field& f) { return f.name == name; });
    if (found == mesh.fields.end())
      throw UsageError("--field '" + name + "' is not in " + options.input);
    kept.push_back(*found);
  }
  mesh.fields = std::move(kept);
  return mesh;
}

int run(const Options& options) {
  pbvr::TetMesh mesh;
  if (pbvr::vtk::isVtkFile(options.input)) {
    try {
      mesh = pbvr::vtk::readMesh(options.input, options.convert);
    } catch (const pbvr::vtk::UnknownFieldError& error) {
      throw UsageError(std::string("--field: ") + error.what());
    }
  } else {
    mesh = readCoreMesh(options);
  }
  if (endsWith(options.output, ".vtu")) {
    pbvr::vtk::writeVtu(options.output, mesh);
  } else {
    pbvr::writePbvrMesh(options.output, mesh);
  }
  std::string fields;
  for (const pbvr::TetMesh::Field& field : mesh.fields)
    fields += (fields.empty() ? "" : ", ") + field.name;
  std::cout << "pbvr-convert: " << options.input << " -> " << options.output << ": "
            << mesh.pointCount() << " points, " << mesh.cellCount() << " tets, fields "
            << (fields.empty() ? "none" : fields) << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvr::tools::runTool("pbvr-convert", [&] {
    const Options options = parse(argc, argv);
    if (options.help) {
      std::cout << kHelp;
      return 0;
    }
    if (options.version) {
      std::cout << "pbvr-convert " PBVR_VERSION "\n";
      return 0;
    }
    return run(options);
  });
}
