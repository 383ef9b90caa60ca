// pbvr-render: renders a tetrahedral mesh file to a PNG from the command line;
// under mpirun each rank renders a part of the mesh (distributed_render.hpp).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "camera_input.hpp"
#include "command_line.hpp"
#include "distributed_render.hpp"
#include "image_output.hpp"
#include "mesh_input.hpp"
#include "options.hpp"
#include "pbvr/config.hpp"
#include "pbvr/pbvr.hpp"
#include "scene_input.hpp"

namespace {

using pbvr::cli::Options;

int writeReference(const Options& options, const pbvr::Scene& scene,
                   const pbvr::TransferFunction& tf, const pbvr::Camera& camera) {
  pbvr::ReferenceSettings reference;
  reference.raysPerSide = options.referenceRays;
  reference.threads = options.settings.threads;
  reference.seed = options.settings.seed;
  pbvr::ReferenceStats stats;
  const pbvr::Image image =
      pbvr::renderReference(scene, tf, camera, options.settings, reference, &stats);
  pbvr::cli::writeOutput(options, image);
  if (!options.quiet)
    std::printf("pbvr-render: reference, %llu rays, %llu segments, %.1f ms -> %s\n",
                static_cast<unsigned long long>(stats.rays),
                static_cast<unsigned long long>(stats.segments), stats.ms,
                options.outputPath.c_str());
  return 0;
}

}  // namespace

namespace pbvr::cli {

int runSingleProcess(const Options& parsed) {
  Options options = parsed;
  if (options.info) {
    std::cout << pbvr::cli::meshInfo(options);
    return 0;
  }
  pbvr::TransferFunction tf = pbvr::cli::loadTransferFunction(options);
  const pbvr::TetMesh mesh = pbvr::cli::loadMesh(options);
  const pbvr::Scene scene(mesh.view(), pbvr::cli::chooseField(options, mesh));
  if (options.unitDistanceFromMesh)
    options.settings.unitDistance = pbvr::cli::unitDistanceOfMesh(scene);
  pbvr::cli::setRange(tf, options, scene);
  const pbvr::Camera camera = pbvr::cli::makeCamera(options, scene.bounds());

  if (options.reference) return writeReference(options, scene, tf, camera);

  pbvr::Image image;
  pbvr::FrameStats stats;
  if (options.frames > 1) {
    pbvr::ProgressiveRenderer progressive(options.backend);
    const auto start = std::chrono::steady_clock::now();
    pbvr::StopReason reason = pbvr::StopReason::Frames;
    progressive.renderUntil(scene, tf, camera, options.settings,
                            {.targetRmse = options.targetError,
                             .timeBudgetMs = options.timeBudgetMs,
                             .maxFrames = options.frames,
                             .adaptive = options.adaptive},
                            &reason);
    image = progressive.average();
    stats = progressive.lastStats();
    // Every frame's; the stages are the last frame's.
    stats.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    stats.stoppedBy = pbvr::stopReasonName(reason);
  } else {
    pbvr::Renderer renderer(options.backend);
    pbvr::Frame frame = renderer.render(scene, tf, camera, options.settings);
    image = std::move(frame.image);
    stats = std::move(frame.stats);
  }
  pbvr::cli::writeOutput(options, image);
  if (!options.statsPath.empty()) pbvr::cli::writeStats(options.statsPath, stats);
  pbvr::cli::printSummary(options, stats);
  return 0;
}

}  // namespace pbvr::cli

int main(int argc, char** argv) {
  return pbvr::tools::runTool("pbvr-render", [&] {
    Options options;
    try {
      options = pbvr::cli::parseOptions(argc, argv);
    } catch (const pbvr::cli::UsageError&) {
      // Under mpirun every rank parses the same line: rank 0 alone says why.
      if (pbvr::cli::launcherRank() > 0) return 2;
      throw;
    }
    if (options.help) {
      std::cout << pbvr::cli::helpText();
      return 0;
    }
    if (options.version) {
      std::cout << "pbvr-render " PBVR_VERSION " (CUDA backend "
                << (pbvr::cudaCompiledIn() ? "compiled in" : "not compiled in") << ", MPI "
                << (pbvr::cli::mpiCompiledIn() ? "compiled in" : "not compiled in") << ")\n";
      return 0;
    }
    if (pbvr::cli::launchedByMpi()) return pbvr::cli::runDistributed(options);
    return pbvr::cli::runSingleProcess(options);
  });
}
