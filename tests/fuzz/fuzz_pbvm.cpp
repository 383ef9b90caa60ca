// Fuzz target: the .pbvm reader (binary), then Scene's validation.
#include <cstdint>

#include "fuzz_input.hpp"
#include "pbvr/error.hpp"
#include "pbvr/io.hpp"
#include "pbvr/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pbvr::TetMesh mesh = pbvr::readPbvrMesh(pbvr::fuzz::asFile(data, size, ".pbvm"));
    if (mesh.cellCount() < 100000 && !mesh.fields.empty()) pbvr::Scene(mesh.view(), "");
  } catch (const pbvr::Error&) {
  }
  return 0;
}
