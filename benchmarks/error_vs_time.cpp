// pbvr benchmark: run time against image error (see README.md in this folder).
//
// For one mesh, TF and view it sweeps the density model (paper, opacity),
// the subpixel level, the particle budget and the number of progressive
// frames, and writes one CSV row per (configuration, frame count) with the
// time spent so far and the error against the exact reference images:
//  * `rmse` etc. against the opacity-correct reference (the volume rendering
//    integral for the TF with its unit distance: the image a user wants);
//  * `own_rmse` etc. against the reference of the configuration's own density
//    model (for paper mode, its extinction depends on p_max / l^2).
//  * opacity mode also with the 3x3 Gaussian ("opacity+gaussian"): blurred,
//    but with far less noise per frame.
// References take minutes on a CPU, so they are cached as .pfm files in the
// cache folder and reused (the GPU machine gets them carried along).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "cli_numbers.hpp"
#include "cli_text.hpp"
#include "command_line.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/pbvr.hpp"

namespace pbvr {
namespace {

struct Options {
  std::string mesh, field, label;
  std::string tf = "rainbow";
  float opacity = 0.5f;
  double unitDistance = 0.0;  // 0: 1/20 of the bounding-box diagonal
  int width = 512, height = 512;
  double azimuth = 30.0, elevation = 20.0;
  BackendKind backend = BackendKind::Auto;
  std::vector<int> levels{1, 2, 4};
  std::vector<std::uint64_t> budgets{1'000'000, 4'000'000, 16'000'000};
  int maxFrames = 64;
  int referenceRays = 4;
  std::string cacheDir = "error-cache";
  std::string csv;
  bool referencesOnly = false;
  /// The target-error loop's targets; --targets runs only that loop.
  std::vector<double> targets{0.02, 0.01, 0.005};
  bool targetsOnly = false;
  /// The target-error loop also with StopRule::adaptive, beside the uniform one.
  bool adaptive = false;
};

constexpr std::string_view kUsage =
    "Usage: bench_error_vs_time --mesh FILE|graded:N [--field NAME] [--label NAME] [--tf PRESET]\n"
    "  [--opacity A] [--unit-distance D] [--size WxH] [--azimuth DEG] [--elevation DEG]\n"
    "  [--backend cpu|cuda|auto] [--levels 1,2,4] [--particles 1000000,4000000]\n"
    "  [--max-frames N] [--reference-rays N] [--cache-dir DIR] [--csv FILE]\n"
    "  [--references-only] [--targets E,E,...  (only the target-error loop)]\n"
    "  [--adaptive  (the target-error loop also with regions where the error is)]\n"
    "Exit status: 0 success, 1 run-time error, 2 usage error.\n";

/// A comma list of at least one value, each parsed by `parse`.
template <typename T, typename Parse>
std::vector<T> parseList(std::string_view option, std::string_view text, Parse parse) {
  std::vector<T> values;
  for (const std::string_view part : tools::split(text, ',')) values.push_back(parse(option, part));
  return values;
}

Options parse(int argc, char** argv, bool& help) {
  using tools::UsageError;
  using Value = std::string_view;
  Options o;
  tools::CommandLine commandLine(/*positionals=*/false);
  commandLine.stopFlag("-h,--help", help);
  commandLine.flag("--references-only", [&] { o.referencesOnly = true; });
  commandLine.flag("--adaptive", [&] { o.adaptive = true; });
  commandLine.option("--mesh", "FILE", [&](Value, Value value) { o.mesh = value; });
  commandLine.option("--field", "NAME", [&](Value, Value value) { o.field = value; });
  commandLine.option("--label", "NAME", [&](Value, Value value) { o.label = value; });
  commandLine.option("--tf", "PRESET", [&](Value, Value value) { o.tf = value; });
  commandLine.option("--opacity", "A", [&](Value option, Value value) {
    o.opacity = tools::parseFloat(option, value, "a number in [0, 1]");
    if (!(o.opacity >= 0.0f && o.opacity <= 1.0f))
      tools::throwBadValue(option, value, "a number in [0, 1]");
  });
  commandLine.option("--unit-distance", "D", [&](Value option, Value value) {
    o.unitDistance = tools::parseDouble(option, value, "a number >= 0 (0: 1/20 of the diagonal)");
    if (!(o.unitDistance >= 0.0))
      tools::throwBadValue(option, value, "a number >= 0 (0: 1/20 of the diagonal)");
  });
  commandLine.option("--size", "WxH", [&](Value option, Value value) {
    const std::vector<std::string_view> parts = tools::split(value, 'x');
    if (parts.size() != 2 || !tools::parseWhole(parts[0], o.width) ||
        !tools::parseWhole(parts[1], o.height) || o.width < 1 || o.height < 1)
      tools::throwBadValue(option, value, "WxH, e.g. 512x512");
  });
  commandLine.option("--azimuth", "DEG", [&](Value option, Value value) {
    o.azimuth = tools::parseDouble(option, value, "an angle in degrees");
  });
  commandLine.option("--elevation", "DEG", [&](Value option, Value value) {
    o.elevation = tools::parseDouble(option, value, "an angle in degrees");
  });
  commandLine.option("--backend", "cpu|cuda|auto", [&](Value option, Value value) {
    try {
      o.backend = parseBackendKind(value);
    } catch (const InvalidArgumentError&) {
      tools::throwBadValue(option, value, "auto, cpu or cuda");
    }
  });
  commandLine.option("--levels", "L,L,...", [&](Value option, Value value) {
    o.levels = parseList<int>(option, value, [](Value name, Value part) {
      return tools::parseIntegerInRange(name, part, 1, 16);
    });
  });
  commandLine.option("--particles", "N,N,...", [&](Value option, Value value) {
    o.budgets = parseList<std::uint64_t>(option, value, tools::parseCount);
  });
  commandLine.option("--targets", "E,E,...", [&](Value option, Value value) {
    o.targets = parseList<double>(option, value, [](Value name, Value part) {
      const double e = tools::parseDouble(name, part, "target errors in (0, 1)");
      if (!(e > 0.0 && e < 1.0)) tools::throwBadValue(name, part, "target errors in (0, 1)");
      return e;
    });
    o.targetsOnly = true;
  });
  commandLine.option("--max-frames", "N", [&](Value option, Value value) {
    o.maxFrames = tools::parseIntegerInRange(option, value, 1, 1000000);
  });
  commandLine.option("--reference-rays", "N", [&](Value option, Value value) {
    o.referenceRays = tools::parseIntegerInRange(option, value, 1, 64);
  });
  commandLine.option("--cache-dir", "DIR", [&](Value, Value value) { o.cacheDir = value; });
  commandLine.option("--csv", "FILE", [&](Value, Value value) { o.csv = value; });
  commandLine.parse(argc, argv);
  if (help) return o;
  if (o.mesh.empty()) throw UsageError("missing --mesh FILE (see --help)");
  if (o.label.empty()) o.label = std::filesystem::path(o.mesh).stem().string();
  return o;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Paper mode's extinction is rho * alpha * A_sub * cos, with A_sub ~ 1 / l^2:
// configurations with the same p_max / l^2 share one reference.
std::string paperKey(std::uint64_t budget, int level) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", static_cast<double>(budget) / (level * level));
  return text;
}

class References {
 public:
  References(const Options& options, const Scene& scene, const TransferFunction& tf,
             const Camera& camera, const RenderSettings& base)
      : options_(options), scene_(scene), tf_(tf), camera_(camera), base_(base) {
    std::filesystem::create_directories(options.cacheDir);
  }

  const Image& opacity() {
    RenderSettings settings = base_;
    settings.density = DensityModel::OpacityCorrect;
    return get("opacity", settings);
  }
  const Image& paper(std::uint64_t budget, int level) {
    RenderSettings settings = base_;
    settings.density = DensityModel::Paper;
    settings.particleBudget = budget;
    settings.subpixelLevel = level;
    return get("paper-" + paperKey(budget, level), settings);
  }

 private:
  const Image& get(const std::string& key, const RenderSettings& settings) {
    if (auto it = images_.find(key); it != images_.end()) return it->second;
    char name[256];
    std::snprintf(name, sizeof name, "%s-%dx%d-az%g-el%g-d%.6g-%s-r%d.pfm", options_.label.c_str(),
                  options_.width, options_.height, options_.azimuth, options_.elevation,
                  settings.unitDistance, key.c_str(), options_.referenceRays);
    const std::filesystem::path path = std::filesystem::path(options_.cacheDir) / name;
    if (std::filesystem::exists(path)) {
      std::cerr << "reference " << key << ": cached " << path.string() << '\n';
      return images_[key] = readPfm(path.string());
    }
    ReferenceSettings reference;
    reference.raysPerSide = options_.referenceRays;
    ReferenceStats stats;
    Image image = renderReference(scene_, tf_, camera_, settings, reference, &stats);
    std::cerr << "reference " << key << ": " << stats.ms / 1000.0 << " s, " << stats.segments
              << " segments -> " << path.string() << '\n';
    writePfm(path.string(), image);
    return images_[key] = std::move(image);
  }

  const Options& options_;
  const Scene& scene_;
  const TransferFunction& tf_;
  const Camera& camera_;
  RenderSettings base_;
  std::map<std::string, Image> images_;
};

// The loop a user gets (pbvr-render --target-error): frames until the
// estimated RMSE is below each target, timed whole, and the true RMSE then.
void targetLoop(const Options& o, const Scene& scene, const TransferFunction& tf,
                const Camera& camera, const RenderSettings& base, const Image& truth) {
  const std::string targetHeader =
      "mesh,backend,device,mode,level,loop,target,frames,region_frames,total_ms,estimated_rmse,"
      "rmse,stopped_by";
  // (stdout only: the CSV keeps one table for error_vs_time_report.py)
  std::cout << targetHeader << '\n';
  for (const double target : o.targets)
    for (const bool adaptive : {false, true}) {
      if (adaptive && !o.adaptive) continue;
      RenderSettings settings = base;
      settings.density = DensityModel::OpacityCorrect;
      settings.subpixelLevel = o.levels.front();
      settings.particleBudget = 1ull << 36;
      ProgressiveRenderer run(o.backend);
      run.renderNext(scene, tf, camera, settings);  // warm-up (uploads, allocations)
      run.reset();
      StopReason reason = StopReason::Frames;
      const auto start = std::chrono::steady_clock::now();
      const Image& average = run.renderUntil(
          scene, tf, camera, settings,
          {.targetRmse = target, .maxFrames = o.maxFrames * 64, .adaptive = adaptive}, &reason);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      const FrameStats& stats = run.lastStats();
      char row[512];
      std::snprintf(row, sizeof row, "%s,%s,%s,opacity,%d,%s,%g,%d,%d,%.4f,%.6g,%.6g,%s",
                    o.label.c_str(), stats.backend.c_str(), stats.device.c_str(),
                    settings.subpixelLevel, adaptive ? "adaptive" : "uniform", target,
                    run.frameCount(), run.regionFrameCount(), ms, run.estimatedRmse(),
                    compareImages(average, truth).rmse, stopReasonName(reason));
      std::cout << row << std::endl;
    }
}

void run(const Options& o) {
  // graded:N: the generated box of N^3 cubes whose volumes span 4 decades
  // (bench_render's rfa and dragon stand-ins are graded:21 and graded:46).
  const TetMesh mesh = o.mesh.rfind("graded:", 0) == 0
                           ? makeGradedBoxMesh({.cubesPerAxis = static_cast<int>(tools::parseCount(
                                                    "--mesh", std::string_view(o.mesh).substr(7))),
                                                .volumeDecades = 4.0})
                           : readMesh(o.mesh);
  const Scene scene(mesh.view(), o.field);
  TransferFunction tf = TransferFunction::preset(o.tf, o.opacity);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  const Camera camera = Camera::frame(scene.bounds(), static_cast<double>(o.width) / o.height,
                                      o.azimuth, o.elevation);
  RenderSettings base;
  base.width = o.width;
  base.height = o.height;
  base.unitDistance = o.unitDistance > 0.0 ? o.unitDistance : scene.bounds().radius() / 10.0;

  References references(o, scene, tf, camera, base);
  const Image& truth = references.opacity();
  if (o.targetsOnly) {
    targetLoop(o, scene, tf, camera, base, truth);
    return;
  }
  for (int level : o.levels)
    for (std::uint64_t budget : o.budgets) references.paper(budget, level);
  if (o.referencesOnly) return;

  std::ofstream csvFile;
  if (!o.csv.empty()) csvFile.open(o.csv);
  const std::string header =
      "mesh,backend,device,mode,particles,level,frames,frame_ms,total_ms,generated,capped,"
      "rmse,psnr,bias,max_abs,own_rmse,own_bias,estimated_rmse";
  std::cout << header << '\n';
  if (csvFile) csvFile << header << '\n';

  ProgressiveRenderer progressive(o.backend);
  // Returns the candidates the density asked for (FrameStats::expectedCandidates).
  auto sweepFrames = [&](const RenderSettings& settings, const std::string& mode,
                         std::uint64_t budget, const Image& own) -> double {
    // Warm-up (uploads, allocations), then a fresh run. A frame's time is the
    // wall time of renderNext: the render and the running average.
    progressive.renderNext(scene, tf, camera, settings);
    progressive.reset();
    std::vector<double> frameMs;
    for (int frames = 1; frames <= o.maxFrames; ++frames) {
      const auto start = std::chrono::steady_clock::now();
      const Image& average = progressive.renderNext(scene, tf, camera, settings);
      frameMs.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
      if ((frames & (frames - 1)) != 0) continue;  // report powers of two
      const ImageError e = compareImages(average, truth);
      const ImageError self = compareImages(average, own);
      const FrameStats& stats = progressive.lastStats();
      const double perFrame = median(frameMs);
      char row[512];
      std::snprintf(row, sizeof row,
                    "%s,%s,%s,%s,%llu,%d,%d,%.4f,%.4f,%llu,%d,%.6g,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g",
                    o.label.c_str(), stats.backend.c_str(), stats.device.c_str(), mode.c_str(),
                    static_cast<unsigned long long>(budget), settings.subpixelLevel, frames,
                    perFrame, perFrame * frames,
                    static_cast<unsigned long long>(stats.particlesGenerated),
                    stats.budgetCapped() ? 1 : 0, e.rmse, e.psnr, e.bias, e.maxAbs, self.rmse,
                    self.bias, progressive.estimatedRmse());
      std::cout << row << std::endl;
      if (csvFile) csvFile << row << '\n';
    }
    return progressive.lastStats().expectedCandidates;
  };

  for (int level : o.levels) {
    // Opacity mode: the density follows the TF, the view and l; the budget
    // only caps it. One uncapped run per level, then caps of 1/2 and 1/8 of
    // what it asked for (a thinner medium: faster, biased).
    RenderSettings settings = base;
    settings.density = DensityModel::OpacityCorrect;
    settings.subpixelLevel = level;
    settings.particleBudget = 1ull << 36;
    const double wanted = sweepFrames(settings, "opacity", 0, truth);
    // The 3x3 Gaussian trades a little blur for much less noise per frame.
    RenderSettings smoothed = settings;
    smoothed.gaussian = true;
    sweepFrames(smoothed, "opacity+gaussian", 0, truth);
    for (const double fraction : {0.5, 0.125}) {
      settings.particleBudget = static_cast<std::uint64_t>(wanted * fraction);
      sweepFrames(settings, "opacity", settings.particleBudget, truth);
    }
    settings.density = DensityModel::Paper;
    for (std::uint64_t budget : o.budgets) {
      settings.particleBudget = budget;
      sweepFrames(settings, "paper", budget, references.paper(budget, level));
    }
  }
  // Depth enhancement changes the image on purpose: its error is reported
  // beside the same configuration without it.
  RenderSettings depth = base;
  depth.density = DensityModel::OpacityCorrect;
  depth.subpixelLevel = o.levels.front();
  depth.particleBudget = 1ull << 36;
  depth.depthEnhancement = true;
  sweepFrames(depth, "opacity+depth", 0, truth);

  targetLoop(o, scene, tf, camera, base, truth);
}

}  // namespace
}  // namespace pbvr

int main(int argc, char** argv) {
  return pbvr::tools::runTool("bench_error_vs_time", [&] {
    bool help = false;
    const pbvr::Options options = pbvr::parse(argc, argv, help);
    if (help) {
      std::cout << pbvr::kUsage;
      return 0;
    }
    pbvr::run(options);
    return 0;
  });
}
