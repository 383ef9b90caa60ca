// pbvr benchmarks: wall time of the exact reference renderer (pbvr/reference.hpp).
//
// A reference frame takes seconds to minutes, so this is a plain program that
// renders each case once and prints its ReferenceStats; Google Benchmark's
// repetitions would add nothing. Usage:
//   bench_reference [spx|box] [paper|opacity] [size] [raysPerSide] [threads]
// (defaults: both meshes, paper mode, 512, 4, every core). "box" is a graded box
// of 32^3 cubes (196,608 tets, volumes over 4 decades, field "radial"), the size
// of bluntfin.vtu (187,395 tets).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/io.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/reference.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace {

std::string dataDir() {
  const char* fromEnv = std::getenv("PBVR_DATA_DIR");
  return fromEnv != nullptr && *fromEnv != '\0' ? fromEnv : PBVR_BENCH_DATA_DIR;
}

void run(const std::string& meshName, pbvr::DensityModel density, int size, int raysPerSide,
         int threads) {
  const pbvr::TetMesh mesh =
      meshName == "box" ? pbvr::makeGradedBoxMesh({.cubesPerAxis = 32, .volumeDecades = 4.0})
                        : pbvr::readMesh(dataDir() + "/spx.inp");
  const pbvr::Scene scene(mesh.view(), meshName == "box" ? "radial" : "");
  // As bench_render: rainbow with a linear opacity ramp to 0.5, azimuth 30, elevation 20.
  pbvr::TransferFunction tf = pbvr::TransferFunction::preset("rainbow", 0.5f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  pbvr::RenderSettings settings;
  settings.width = size;
  settings.height = size;
  settings.density = density;
  // Opacity-correct: the TF opacity holds for a tenth of the mesh's radius.
  settings.unitDistance = 0.1 * scene.bounds().radius();
  const pbvr::Camera camera = pbvr::Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
  pbvr::ReferenceSettings reference;
  reference.raysPerSide = raysPerSide;
  reference.threads = threads;
  pbvr::ReferenceStats stats;
  const pbvr::Image image = pbvr::renderReference(scene, tf, camera, settings, reference, &stats);
  double coverage = 0.0;
  for (const pbvr::Rgba& p : image.pixels) coverage += p.a;
  std::printf(
      "%s (%lld tets) %s %dx%d, %dx%d rays/pixel: %.1f s, %llu rays, %llu segments, "
      "mean alpha %.3f\n",
      meshName.c_str(), static_cast<long long>(scene.cellCount()),
      density == pbvr::DensityModel::Paper ? "paper" : "opacity-correct", size, size, raysPerSide,
      raysPerSide, stats.ms / 1000.0, static_cast<unsigned long long>(stats.rays),
      static_cast<unsigned long long>(stats.segments), coverage / image.pixels.size());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string meshArg = argc > 1 ? argv[1] : "";
    const std::string modeArg = argc > 2 ? argv[2] : "paper";
    const int size = argc > 3 ? std::atoi(argv[3]) : 512;
    const int raysPerSide = argc > 4 ? std::atoi(argv[4]) : 4;
    const int threads = argc > 5 ? std::atoi(argv[5]) : 0;
    const pbvr::DensityModel density =
        modeArg == "opacity" ? pbvr::DensityModel::OpacityCorrect : pbvr::DensityModel::Paper;
    for (const char* name : {"spx", "box"})
      if (meshArg.empty() || meshArg == name) run(name, density, size, raysPerSide, threads);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_reference: error: %s\n", e.what());
    return 1;
  }
}
