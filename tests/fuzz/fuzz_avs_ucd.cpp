// Fuzz target: the AVS UCD reader, then Scene's validation of what it read.
// Any input may be rejected with a pbvr::Error; anything else (a crash, an
// uncaught exception of another type, a sanitizer report) is a bug.
#include <cstdint>

#include "fuzz_input.hpp"
#include "pbvr/error.hpp"
#include "pbvr/io.hpp"
#include "pbvr/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pbvr::TetMesh mesh = pbvr::readAvsUcd(pbvr::fuzz::asFile(data, size, ".inp"));
    if (mesh.cellCount() < 100000 && !mesh.fields.empty()) pbvr::Scene(mesh.view(), "");
  } catch (const pbvr::Error&) {
  }
  return 0;
}
