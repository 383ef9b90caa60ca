// Fuzz targets vtk_legacy and vtk_xml: VTK's legacy (.vtk) and XML (.vtu)
// readers through the adapter's wrapper, which must turn any malformed file
// into a pbvr::Error; then Scene's validation. PBVR_FUZZ_SUFFIX picks the reader.
#include <cstdint>

#include "fuzz_input.hpp"
#include "pbvr/error.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/vtk/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pbvr::TetMesh mesh =
        pbvr::vtk::readMesh(pbvr::fuzz::asFile(data, size, PBVR_FUZZ_SUFFIX));
    if (mesh.cellCount() < 100000 && !mesh.fields.empty()) pbvr::Scene(mesh.view(), "");
  } catch (const pbvr::Error&) {
  }
  return 0;
}
