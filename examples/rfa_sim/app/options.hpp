// pbvr-rfa's command line (tools/common's conventions: exit status 2 for a
// bad command line, 1 for a failed run).
#pragma once

#include <optional>
#include <string>

#include "insitu_view.hpp"
#include "rfa/parameters.hpp"

namespace rfa::app {

enum class SolverPath { Auto, Cpu, Gpu };

struct Options {
  std::string outDir;
  std::string meshPath;      // a .pbvm from --save-mesh; empty: mesh with gmsh
  std::string saveMeshPath;  // write the mesh used there
  std::optional<int> tets;   // default: 55,000 on the GPU, 30,000 on the CPU
  Treatment treatment;
  int every = 10;  // render every K steps (and the last)
  SolverPath path = SolverPath::Auto;
  ViewSettings view;
  bool gui = false;  // pbvr-view's window beside the run
  bool help = false;
  bool version = false;
};

extern const char* const kHelp;

/// Throws pbvr::tools::UsageError.
Options parseOptions(int argc, const char* const* argv);

}  // namespace rfa::app
