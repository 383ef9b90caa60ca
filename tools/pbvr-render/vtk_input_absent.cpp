// pbvr-render without the VTK adapter: VTK files reach the core reader, whose
// error says that they need the adapter.
#include "mesh_input.hpp"

namespace pbvr::cli {

bool readsWithVtk(const std::string&) {
  return false;
}

TetMesh loadVtkMesh(const Options&) {
  return {};
}

MeshSummary summarizeVtkMesh(const Options&) {
  return {};
}

}  // namespace pbvr::cli
