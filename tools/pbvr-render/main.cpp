// pbvr-render: renders a tetrahedral mesh file to a PNG from the command line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include "command_line.hpp"
#include "mesh_input.hpp"
#include "options.hpp"
#include "pbvr/config.hpp"
#include "pbvr/pbvr.hpp"
#include "scene_input.hpp"
#include "stats_json.hpp"

namespace {

using pbvr::cli::Options;
using pbvr::cli::UsageError;

double length(const pbvr::Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

pbvr::Vec3 difference(const pbvr::Vec3& a, const pbvr::Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

pbvr::Camera buildCamera(const Options& options, const pbvr::Bounds& bounds) {
  const double aspect =
      static_cast<double>(options.settings.width) / static_cast<double>(options.settings.height);
  const pbvr::Camera framed =
      pbvr::Camera::frame(bounds, aspect, options.azimuthDegrees, options.elevationDegrees,
                          options.fovYDegrees, options.projection);
  pbvr::Camera camera = framed;
  if (options.eye) {
    camera.eye = *options.eye;
    camera.target = options.target.value_or(bounds.center());
    camera.up = options.up.value_or(pbvr::Vec3{0.0, 1.0, 0.0});
    camera.fitDepthRange(bounds);
  } else if (options.distance || options.target) {
    const pbvr::Vec3 target = options.target.value_or(bounds.center());
    const double distance = options.distance.value_or(framed.distance());
    const double sceneRadius = length(difference(target, bounds.center())) + bounds.radius();
    camera = pbvr::Camera::orbit(target, distance, options.azimuthDegrees, options.elevationDegrees,
                                 sceneRadius, options.fovYDegrees);
    camera.projection = framed.projection;
    camera.orthoHeight = framed.orthoHeight;
  }
  if (options.nearPlane) camera.nearPlane = *options.nearPlane;
  if (options.farPlane) camera.farPlane = *options.farPlane;
  camera.validate();
  return camera;
}

// The camera comes from the command line alone (the mesh only adds its
// bounds), so whatever the library rejects in it is a usage error.
pbvr::Camera makeCamera(const Options& options, const pbvr::Scene& scene) {
  try {
    return buildCamera(options, scene.bounds());
  } catch (const pbvr::InvalidArgumentError& error) {
    throw UsageError(std::string("bad camera: ") + error.what());
  }
}

void writeStats(const std::string& path, const pbvr::FrameStats& stats) {
  if (path == "-") {
    std::cout << pbvr::tools::statsJson(stats) << '\n';
    return;
  }
  std::ofstream file(path);
  file << pbvr::tools::statsJson(stats) << '\n';
  if (!file) throw pbvr::FileError("cannot write the stats file " + path);
}

bool hasPfmSuffix(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".pfm") == 0;
}

// .pfm keeps the float RGB exactly (for error measurements); anything else is
// an 8-bit PNG. RGB is already composited over --background while A is the
// subpixel coverage; PNG alpha is not premultiplied, so keeping A would make
// viewers composite the background a second time: the PNG shows what was
// rendered.
void writeImage(const std::string& path, pbvr::Image image) {
  if (hasPfmSuffix(path)) {
    pbvr::writePfm(path, image);
    return;
  }
  for (pbvr::Rgba& pixel : image.pixels) pixel.a = 1.0f;
  pbvr::writePng(path, image);
}

int writeReference(const Options& options, const pbvr::Scene& scene,
                   const pbvr::TransferFunction& tf, const pbvr::Camera& camera) {
  pbvr::ReferenceSettings reference;
  reference.raysPerSide = options.referenceRays;
  reference.threads = options.settings.threads;
  reference.seed = options.settings.seed;
  pbvr::ReferenceStats stats;
  const pbvr::Image image =
      pbvr::renderReference(scene, tf, camera, options.settings, reference, &stats);
  writeImage(options.outputPath, image);
  if (!options.quiet)
    std::printf("pbvr-render: reference, %llu rays, %llu segments, %.1f ms -> %s\n",
                static_cast<unsigned long long>(stats.rays),
                static_cast<unsigned long long>(stats.segments), stats.ms,
                options.outputPath.c_str());
  return 0;
}

int run(const Options& parsed) {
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
  const pbvr::Camera camera = makeCamera(options, scene);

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
                             .maxFrames = options.frames},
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
  writeImage(options.outputPath, image);
  if (!options.statsPath.empty()) writeStats(options.statsPath, stats);

  // The summary would corrupt JSON that goes to stdout, so it yields to it.
  if (!options.quiet && options.statsPath != "-") {
    const pbvr::FrameStats& s = stats;
    std::printf(
        "pbvr-render: %s (%s), %lld cells, %llu particles (%llu emitted), %d frame%s, %.1f ms "
        "-> %s\n",
        s.backend.c_str(), s.device.c_str(), static_cast<long long>(s.cells),
        static_cast<unsigned long long>(s.particlesGenerated),
        static_cast<unsigned long long>(s.particlesEmitted), s.framesAccumulated,
        s.framesAccumulated == 1 ? "" : "s", s.totalMs, options.outputPath.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvr::tools::runTool("pbvr-render", [&] {
    const Options options = pbvr::cli::parseOptions(argc, argv);
    if (options.help) {
      std::cout << pbvr::cli::helpText();
      return 0;
    }
    if (options.version) {
      std::cout << "pbvr-render " PBVR_VERSION " (CUDA backend "
                << (pbvr::cudaCompiledIn() ? "compiled in" : "not compiled in") << ")\n";
      return 0;
    }
    return run(options);
  });
}
