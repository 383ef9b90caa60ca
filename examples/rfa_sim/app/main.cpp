// pbvr-rfa: the project's main job. Meshes a block of liver with a needle
// electrode and a vessel (gmsh), runs a radio-frequency ablation (sim/ on the
// CPU, gpu/ on the GPU) and renders it in-situ with pbvr every K steps; on
// failure it stops with one message and keeps what it wrote.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "history.hpp"
#include "insitu_view.hpp"
#include "live_window.hpp"
#include "options.hpp"
#include "pbvr/config.hpp"
#include "rfa/arrhenius.hpp"
#include "rfa/model.hpp"
#include "treatment.hpp"
#include "vtu_writer.hpp"
#if RFA_HAVE_GMSH
#include "rfa/mesher.hpp"
#endif

namespace rfa::app {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The lesion: where the probability of cell death exceeds 1 - 1/e = 0.63
// (Omega > 1), the usual threshold of thermal-damage models.
constexpr double kLesionThreshold = 0.63;

std::vector<double> deathProbabilities(const std::vector<double>& damage) {
  std::vector<double> p(damage.size());
  std::transform(damage.begin(), damage.end(), p.begin(),
                 [](double omega) { return deathProbability(omega); });
  return p;
}

Mesh loadMesh(const Options& options, bool gpu, double& seconds) {
  const Clock::time_point start = Clock::now();
  Mesh mesh;
  if (!options.meshPath.empty()) {
    mesh = readMesh(options.meshPath);
  } else {
#if RFA_HAVE_GMSH
    Geometry geometry;
    geometry.targetTets = options.tets.value_or(gpu ? 55'000 : 30'000);
    mesh = meshLiverBlock(geometry);
#else
    (void)gpu;
    throw std::runtime_error(
        "this pbvr-rfa was built without gmsh: pass --mesh FILE (made with --save-mesh)");
#endif
  }
  if (!options.saveMeshPath.empty()) writeMesh(options.saveMeshPath, mesh);
  seconds = msSince(start) / 1000.0;
  return mesh;
}

std::string clock(double seconds) {
  const int s = static_cast<int>(std::lround(std::max(0.0, seconds)));
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

struct Totals {
  int steps = 0, frames = 0, framesSkipped = 0;
  long long cgIterations = 0;
  double solverMs = 0.0, renderMs = 0.0, pngMs = 0.0, wallMs = 0.0, meshSeconds = 0.0;
  std::int64_t bytesUploaded = 0, bytesConverted = 0;
};

nlohmann::json summary(const Options& options, const Mesh& mesh, const TreatmentRun& run,
                       const InSituView& view, const Totals& totals,
                       const std::vector<HistoryPoint>& history, const std::string& status) {
  const HistoryPoint last = history.empty() ? HistoryPoint{} : history.back();
  const auto perStep = [&](double ms) { return totals.steps ? ms / totals.steps : 0.0; };
  const auto perFrame = [&](double ms) { return totals.frames ? ms / totals.frames : 0.0; };
  return {
      {"status", status},
      {"steps", totals.steps},
      {"solver_ms_per_step", perStep(totals.solverMs)},
      {"render_ms_per_frame", perFrame(totals.renderMs)},
      {"lesion_volume_cm3", last.lesionCm3},
      {"max_temperature_c", last.maxTemperatureC},
      {"time_s", last.timeS},
      {"frames", totals.frames},
      {"frames_skipped", totals.framesSkipped},
      {"fields_per_frame", options.view.fields.size()},
      {"png_ms_per_frame", perFrame(totals.pngMs)},
      {"png_encode_ms_per_frame", perFrame(view.pngEncodeMs())},
      {"wall_ms_per_step", perStep(totals.wallMs)},
      {"render_share", totals.solverMs + totals.renderMs > 0.0
                           ? totals.renderMs / (totals.solverMs + totals.renderMs)
                           : 0.0},
      // What --gpu-budget shares out: the renderer's part of the loop's wall time.
      {"render_wall_share", totals.wallMs > 0.0 ? totals.renderMs / totals.wallMs : 0.0},
      {"cg_iterations_per_step", totals.steps ? double(totals.cgIterations) / totals.steps : 0.0},
      {"bytes_uploaded", totals.bytesUploaded},
      {"bytes_converted", totals.bytesConverted},
      {"points", mesh.pointCount()},
      {"tets", mesh.tetCount()},
      {"mesh_seconds", totals.meshSeconds},
      {"solver", run.solverName()},
      {"renderer_backend", view.backendName()},
      {"voltage_v", options.treatment.voltage},
      {"power_w", run.potential().power},
      {"time_step_s", options.treatment.timeStep},
      {"render_every", options.every},
      {"gpu_budget_share", options.view.gpuShare},
      {"image", {options.view.width, options.view.height}}};
}

// The treatment on `mesh`, its frames and outputs; `observer` (the live
// window) hears of every step when given.
int runTreatment(const Options& options, const Mesh& mesh, bool wantGpu, double meshSeconds,
                 StepObserver* observer) {
  Totals totals;
  totals.meshSeconds = meshSeconds;
  const Tissue tissue = liverTissue();
  std::unique_ptr<TreatmentRun> run = wantGpu ? makeGpuRun(mesh, tissue, options.treatment)
                                              : makeCpuRun(mesh, tissue, options.treatment);
  ViewSettings viewSettings = options.view;
  viewSettings.backend = wantGpu ? pbvr::BackendKind::Cuda : pbvr::BackendKind::Cpu;
  InSituView view(mesh, *run, viewSettings);
  const int steps = std::max(
      1, static_cast<int>(std::lround(options.treatment.duration / options.treatment.timeStep)));
  std::fprintf(stderr,
               "pbvr-rfa: %d tets, %d points; %d steps of %g s at %g V (%.2f W); solver %s, "
               "pbvr on %s\n",
               mesh.tetCount(), mesh.pointCount(), steps, options.treatment.timeStep,
               options.treatment.voltage, run->potential().power, run->solverName().c_str(),
               view.backendName().c_str());
  std::vector<HistoryPoint> history;
  const std::string& out = options.outDir;
  const Clock::time_point loopStart = Clock::now();
  const auto writeCourse = [&](const std::string& status) {
    writeHistoryCsv(out + "/history.csv", history);
    writeHistorySvg(out + "/history.svg", history);
    totals.wallMs = msSince(loopStart);
    std::ofstream(out + "/summary.json")
        << summary(options, mesh, *run, view, totals, history, status).dump(2) << '\n';
  };
  try {
    for (int step = 1; step <= steps; ++step) {
      if (observer) observer->beforeStep(step, run->time());
      const Clock::time_point stepStart = Clock::now();
      totals.cgIterations += run->step().iterations;
      totals.solverMs += msSince(stepStart);
      ++totals.steps;
      if (observer) observer->afterStep(step, *run);
      if (step % options.every != 0 && step != steps) continue;
      // A frame the GPU budget cannot afford yet is left out (the PNGs stay
      // numbered in order; the last step is always rendered, so the final
      // state is on the last PNG); the history still gets its point.
      if (step == steps || view.frameDue()) {
        const FrameReport frame = view.render(run->renderFields(), out, totals.frames++);
        totals.renderMs += frame.renderMs;
        totals.pngMs += frame.pngMs;
        totals.bytesUploaded += frame.bytesUploaded;
        totals.bytesConverted += frame.bytesConverted;
      } else {
        ++totals.framesSkipped;
      }
      const double lesion = volumeAbove(mesh, deathProbabilities(run->damage()), kLesionThreshold);
      history.push_back({run->time(), lesion * 1e6, run->maxTemperatureK() - 273.15});
      const double elapsed = msSince(loopStart) / 1000.0;
      std::fprintf(stderr,
                   "\rpbvr-rfa: step %d/%d, t = %.0f s, max %.1f C, lesion %.2f cm3, "
                   "%s left   ",
                   step, steps, run->time(), history.back().maxTemperatureC,
                   history.back().lesionCm3, clock(elapsed * (steps - step) / step).c_str());
    }
    std::fprintf(stderr, "\n");
    view.finishPngs();
  } catch (const std::exception&) {
    std::fprintf(stderr, "\n");
    writeCourse("failed");  // what was written so far stays
    throw;
  }
  const std::vector<double> temperature = run->temperatureK();
  std::vector<double> celsius(temperature.size());
  std::transform(temperature.begin(), temperature.end(), celsius.begin(),
                 [](double t) { return t - 273.15; });
  const std::vector<double> damage = run->damage();
  std::vector<double> tags(mesh.pointTags.begin(), mesh.pointTags.end());
  writeVtu(out + "/final.vtu", mesh,
           {{"temperature_c", celsius},
            {"death_probability", deathProbabilities(damage)},
            {"damage", damage},
            {"potential_v", run->potential().phi},
            {"boundary", tags}},
           {{"joule_heat_w_m3", run->potential().jouleHeat}});
  writeCourse("ok");
  const HistoryPoint& last = history.back();
  std::printf(
      "pbvr-rfa: %d steps, solver %.2f ms a step, render %.2f ms a frame; lesion %.2f cm3, "
      "max %.1f C; wrote %s/summary.json\n",
      totals.steps, totals.solverMs / totals.steps, totals.renderMs / totals.frames, last.lesionCm3,
      last.maxTemperatureC, out.c_str());
  return 0;
}

int run(const Options& options) {
  std::filesystem::create_directories(options.outDir);
  const bool wantGpu =
      options.path == SolverPath::Gpu || (options.path == SolverPath::Auto && gpuAvailable());
  if (options.path == SolverPath::Gpu && !gpuAvailable())
    throw std::runtime_error("--solver gpu: no GPU here (or a build without CUDA)");
  double meshSeconds = 0.0;
  const Mesh mesh = loadMesh(options, wantGpu, meshSeconds);
  if (!options.gui) return runTreatment(options, mesh, wantGpu, meshSeconds, nullptr);
  return runWithLiveWindow(mesh, options.view.fields.front(), [&](StepObserver& observer) {
    return runTreatment(options, mesh, wantGpu, meshSeconds, &observer);
  });
}

}  // namespace
}  // namespace rfa::app

int main(int argc, char** argv) {
  return pbvr::tools::runTool("pbvr-rfa", [&] {
    const rfa::app::Options options = rfa::app::parseOptions(argc, argv);
    if (options.help) {
      std::cout << rfa::app::kHelp;
      return 0;
    }
    if (options.version) {
      std::cout << "pbvr-rfa " PBVR_VERSION "\n";
      return 0;
    }
    return rfa::app::run(options);
  });
}
