// pbvr benchmarks: whole frames through the public API (see README.md in this folder).
//
// Every benchmark is registered at run time, once per backend: "cpu" always, "cuda" when
// a device is present. The iteration time is the frame's own totalMs, reported through
// UseManualTime: render() returns after the device has finished, so it covers its work.
#include <benchmark/benchmark.h>
#include <algorithm>
#include <chrono>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/config.hpp"
#include "pbvr/error.hpp"
#include "pbvr/io.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"
#if PBVR_HAVE_CUDA
#include <cuda_runtime.h>

#include "pbvr/insitu.hpp"
#endif

namespace pbvr {
namespace {

// Linear opacity ramp 0..0.5 over the radial field of the box meshes: particles fill the
// box uniformly (paper mode), the mean of |x| / sqrt(3) over the box is about 0.55, so
// about 27% of the generated particles are emitted.
constexpr float kMaxOpacity = 0.5f;
constexpr const char* kPreset = "rainbow";
constexpr double kAzimuthDegrees = 30.0;
constexpr double kElevationDegrees = 20.0;
// Frames up to 100 ms still get 10 timed iterations on the GPU.
constexpr double kGpuMinTimeSeconds = 1.0;
constexpr double kGpuWarmUpSeconds = 0.2;

struct FrameCase {
  std::string mesh;  // "rfa", "dragon", "spx" or "bluntfin"
  int width = 1200;
  int height = 800;
  int subpixelLevel = 3;
  std::uint64_t particles = 6'000'000;
  /// Fraction of the scalar range (its low end) the TF makes transparent; the
  /// rest is the preset's ramp.
  double transparent = 0.0;
  bool imageOnDevice = false;
  bool cameraOnly = false;  // every frame the same seed, a new camera: the budget is kept
  bool stageTimes = true;   // RenderSettings::stageTimes
  /// The in-situ frame: each frame first updates the field (new values in the
  /// solver's array, read in place: Scene(scene, field, Borrow)), as a solver
  /// that renders every k steps pays it. The update's host time is part of
  /// the frame's time (ms_update).
  bool fieldUpdate = false;
  /// Pre-classification colours the vertices and interpolates RGBA per
  /// particle: another sampling path than post's TF lookup.
  Classification classification = Classification::Post;
};

std::string dataDir() {
  const char* fromEnv = std::getenv("PBVR_DATA_DIR");
  return fromEnv != nullptr && *fromEnv != '\0' ? fromEnv : PBVR_BENCH_DATA_DIR;
}

TetMesh loadMesh(const std::string& name) {
  // The seed's RF-ablation mesh has ~55,000 tets whose volumes span 4 decades; its
  // Dragon has ~580,000. Graded boxes of the same size and spread stand in for both.
  if (name == "rfa") return makeGradedBoxMesh({.cubesPerAxis = 21, .volumeDecades = 4.0});
  if (name == "dragon") return makeGradedBoxMesh({.cubesPerAxis = 46, .volumeDecades = 4.0});
  // Blunt Fin as pbvr-convert writes it (the GPU machine has no VTK).
  const std::string path = dataDir() + (name == "spx" ? "/spx.inp" : "/" + name + ".pbvm");
  if (!std::filesystem::exists(path))
    throw FileError(path + " not found: set PBVR_DATA_DIR to the folder with spx.inp (and " +
                    "bluntfin.pbvm, from pbvr-convert bluntfin.vtu bluntfin.pbvm --field Density)");
  return readMesh(path);
}

// Scenes are built once per process: mesh generation and validation are not what the
// benchmarks measure.
const Scene& sceneFor(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  auto found = scenes.find(name);
  if (found == scenes.end()) {
    const TetMesh mesh = loadMesh(name);
    const std::string field =
        name == "rfa" || name == "dragon" ? std::string("radial") : mesh.fields.at(0).name;
    found = scenes.emplace(name, std::make_unique<Scene>(mesh.view(), field)).first;
  }
  return *found->second;
}

// One renderer per backend for the whole run, as an application keeps one: device
// buffers and uploaded scenes survive from one benchmark to the next.
Renderer& rendererFor(BackendKind backend) {
  static std::map<BackendKind, std::unique_ptr<Renderer>> renderers;
  auto& renderer = renderers[backend];
  if (!renderer) renderer = std::make_unique<Renderer>(backend);
  return *renderer;
}

std::string counterName(const std::string& stage) {
  std::string name = "ms_";
  for (const char c : stage)
    name += std::isalnum(static_cast<unsigned char>(c))
                ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
                : '_';
  return name;
}

struct FrameTotals {
  std::int64_t frames = 0;
  std::int64_t cells = 0;
  double generated = 0.0;
  double emitted = 0.0;
  double culled = 0.0;
  double projected = 0.0;
  double totalMs = 0.0;
  std::vector<double> frameMs;                          // for the median
  std::vector<std::pair<std::string, double>> stageMs;  // pipeline order

  void add(const FrameStats& stats) {
    ++frames;
    cells = stats.cells;
    generated += static_cast<double>(stats.particlesGenerated);
    emitted += static_cast<double>(stats.particlesEmitted);
    culled += static_cast<double>(stats.particlesCulled);
    projected += static_cast<double>(stats.particlesProjected);
    totalMs += stats.totalMs;
    frameMs.push_back(stats.totalMs);
    for (const auto& [stage, ms] : stats.stageMs) {
      auto it = stageMs.begin();
      while (it != stageMs.end() && it->first != stage) ++it;
      if (it == stageMs.end())
        stageMs.emplace_back(stage, ms);
      else
        it->second += ms;
    }
  }

  /// `budget`: p_max, the candidates the seed's rejection sampling would draw.
  void report(benchmark::State& state, double budget) const {
    if (frames == 0) return;
    const double frameCount = static_cast<double>(frames);
    const double seconds = totalMs / 1000.0;
    state.counters["particles_generated_per_s"] = seconds > 0.0 ? generated / seconds : 0.0;
    state.counters["particles_emitted_per_s"] = seconds > 0.0 ? emitted / seconds : 0.0;
    state.counters["generated"] = generated / frameCount;
    state.counters["emitted"] = emitted / frameCount;
    state.counters["culled"] = culled / frameCount;
    state.counters["projected"] = projected / frameCount;
    state.counters["cells"] = static_cast<double>(cells);
    // The generation stage alone: candidates drawn (not culled) and particles
    // projected (each one atomic minimum) per second of it.
    for (const auto& [stage, ms] : stageMs)
      if (stage == "generate" && ms > 0.0) {
        state.counters["generate_candidates_per_s"] = (generated - culled) / (ms / 1000.0);
        state.counters["generate_projected_per_s"] = projected / (ms / 1000.0);
        // Thinning draws only the candidates the TF can keep; the seed would
        // draw p_max of them and reject the rest.
        state.counters["generate_budget_per_s"] = budget * frameCount / (ms / 1000.0);
      }
    for (const auto& [stage, ms] : stageMs) state.counters[counterName(stage)] = ms / frameCount;
    state.counters["total_ms"] = totalMs / frameCount;
    // The median frame, less sensitive to a stray slow frame than the mean.
    std::vector<double> sorted = frameMs;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    state.counters["median_ms"] = sorted[sorted.size() / 2];
  }
};

void renderFrames(benchmark::State& state, const FrameCase& frameCase, BackendKind backend) {
  try {
    const Scene& scene = sceneFor(frameCase.mesh);
    TransferFunction tf = TransferFunction::preset(kPreset, kMaxOpacity);
    if (frameCase.transparent > 0.0) {
      std::vector<Rgba> table = tf.table();
      const auto clear = static_cast<std::size_t>(frameCase.transparent * table.size());
      for (std::size_t k = 0; k < clear && k < table.size(); ++k) table[k].a = 0.0f;
      tf = TransferFunction(table, 0.0f, 1.0f);
    }
    tf.setRange(scene.scalarMin(), scene.scalarMax());
    RenderSettings settings;
    settings.width = frameCase.width;
    settings.height = frameCase.height;
    settings.subpixelLevel = frameCase.subpixelLevel;
    settings.particleBudget = frameCase.particles;
    settings.classification = frameCase.classification;
    if (frameCase.imageOnDevice) settings.imageMemory = ImageMemory::Device;
    settings.stageTimes = frameCase.stageTimes;
    Camera camera =
        Camera::frame(scene.bounds(), static_cast<double>(frameCase.width) / frameCase.height,
                      kAzimuthDegrees, kElevationDegrees);
    Renderer& renderer = rendererFor(backend);

    // Untimed: the first frame uploads the scene (GPU) and allocates the buffers;
    // every timed frame still computes its budget, since the rounding depends on the seed.
    Frame frame = renderer.render(scene, tf, camera, settings);
    FrameTotals totals;
    double azimuth = kAzimuthDegrees;
    // Two versions of the field, alternated: the values change every frame
    // (so the per-cell bounds must be recomputed) and stay in the TF's range.
    std::vector<float> fields[2];
    if (frameCase.fieldUpdate) {
      fields[0].assign(scene.scalar().begin(), scene.scalar().end());
      fields[1] = fields[0];
      const float lo = scene.scalarMin();
      // 2% lower: the same work as the first version, other values.
      for (float& v : fields[1]) v = lo + 0.98f * (v - lo);
    }
    double updateMs = 0.0;
    for (auto _ : state) {
      if (frameCase.fieldUpdate) {
        const std::vector<float>& values = fields[totals.frames % 2];
        const auto start = std::chrono::steady_clock::now();
        const Scene updated(
            scene, FieldView{scene.fieldName(), ArrayView::of(values.data(), scene.pointCount())},
            SceneArrays::Borrow);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        renderer.render(updated, tf, camera, settings, frame);
        frame.stats.totalMs += ms;
        updateMs += ms;
        state.SetIterationTime(frame.stats.totalMs / 1000.0);
        totals.add(frame.stats);
        continue;
      }
      if (frameCase.cameraOnly) {
        // A viewer turning the mesh: the budget is kept from frame to frame.
        azimuth += 1.0;
        camera =
            Camera::frame(scene.bounds(), static_cast<double>(frameCase.width) / frameCase.height,
                          azimuth, kElevationDegrees);
      } else {
        // New seeds each frame, as progressive accumulation renders them.
        ++settings.seed;
      }
      renderer.render(scene, tf, camera, settings, frame);  // reuses the image memory
      state.SetIterationTime(frame.stats.totalMs / 1000.0);
      totals.add(frame.stats);
    }
    state.SetLabel(frame.stats.device);
    totals.report(state, static_cast<double>(settings.particleBudget));
    if (frameCase.fieldUpdate && totals.frames > 0) {
      state.counters["ms_update"] = updateMs / static_cast<double>(totals.frames);
      state.counters["bytes_uploaded"] = static_cast<double>(frame.stats.bytesUploaded);
    }
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
  }
}

#if PBVR_HAVE_CUDA
/// GPU memory for the in-situ frames' solver arrays, freed at scope exit.
template <typename T>
class SolverArray {
 public:
  explicit SolverArray(std::span<const T> host) {
    if (cudaMalloc(&data_, host.size() * sizeof(T)) != cudaSuccess ||
        cudaMemcpy(data_, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice) !=
            cudaSuccess)
      throw Error("bench_render: cudaMalloc/cudaMemcpy of the solver's arrays failed");
  }
  ~SolverArray() { cudaFree(data_); }
  SolverArray(const SolverArray&) = delete;
  SolverArray& operator=(const SolverArray&) = delete;
  const T* data() const { return data_; }

 private:
  T* data_ = nullptr;
};

/// The in-situ frame of a solver whose arrays are in GPU memory: each frame
/// shares the field anew (the solver's other buffer: an update validated and
/// measured on the device) and renders it, the image left on the device.
void renderInSituDevice(benchmark::State& state, const FrameCase& frameCase) {
  try {
    const Scene& scene = sceneFor(frameCase.mesh);
    const std::int64_t points = scene.pointCount();
    std::vector<float> second(scene.scalar().begin(), scene.scalar().end());
    for (float& v : second) v = scene.scalarMin() + 0.98f * (v - scene.scalarMin());
    const SolverArray<float> x(scene.px()), y(scene.py()), z(scene.pz());
    const SolverArray<std::int32_t> tets(scene.tets());
    const SolverArray<float> fields[2] = {SolverArray<float>(scene.scalar()),
                                          SolverArray<float>(std::span<const float>(second))};
    InSituContext context({.backend = BackendKind::Cuda});
    RenderSettings settings;
    settings.width = frameCase.width;
    settings.height = frameCase.height;
    settings.subpixelLevel = frameCase.subpixelLevel;
    settings.particleBudget = frameCase.particles;
    settings.imageMemory = ImageMemory::Device;
    context.setSettings(settings);
    TransferFunction tf = TransferFunction::preset(kPreset, kMaxOpacity);
    tf.setRange(scene.scalarMin(), scene.scalarMax());
    context.setTransferFunction(tf);
    context.setCamera(Camera::frame(scene.bounds(),
                                    static_cast<double>(frameCase.width) / frameCase.height,
                                    kAzimuthDegrees, kElevationDegrees));
    context.shareMesh(PointsView::separate(x.data(), y.data(), z.data(), points),
                      TetsView::of(tets.data(), scene.cellCount()));
    context.shareField("f", ArrayView::of(fields[0].data(), points));
    context.render();  // untimed: allocations
    FrameTotals totals;
    double updateMs = 0.0, gpuMs = 0.0;
    std::uint64_t uploaded = 0;
    for (auto _ : state) {
      const auto start = std::chrono::steady_clock::now();
      context.shareField("f", ArrayView::of(fields[(totals.frames + 1) % 2].data(), points));
      const auto shared = std::chrono::steady_clock::now();
      context.render();
      const auto end = std::chrono::steady_clock::now();
      FrameStats stats = context.stats();
      stats.totalMs = std::chrono::duration<double, std::milli>(end - start).count();
      updateMs += std::chrono::duration<double, std::milli>(shared - start).count();
      gpuMs += stats.gpuMs;
      uploaded += stats.bytesUploaded;
      state.SetIterationTime(stats.totalMs / 1000.0);
      totals.add(stats);
    }
    state.SetLabel(context.stats().device);
    totals.report(state, static_cast<double>(settings.particleBudget));
    if (totals.frames > 0) {
      state.counters["ms_update"] = updateMs / static_cast<double>(totals.frames);
      state.counters["gpu_ms"] = gpuMs / static_cast<double>(totals.frames);
      state.counters["bytes_uploaded"] = static_cast<double>(uploaded);  // all frames
    }
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
  }
}
#endif

void registerFrame(const std::string& name, const FrameCase& frameCase, BackendKind backend) {
  auto* bench = benchmark::RegisterBenchmark(
      name.c_str(),
      [frameCase, backend](benchmark::State& state) { renderFrames(state, frameCase, backend); });
  bench->UseManualTime()->Unit(benchmark::kMillisecond);
  if (backend == BackendKind::Cuda) {
    bench->MinWarmUpTime(kGpuWarmUpSeconds)->MinTime(kGpuMinTimeSeconds);
  } else {
    // A 60M-particle frame takes seconds on a small CPU: a fixed, short run.
    const std::uint64_t particles = frameCase.particles;
    bench->Iterations(particles >= 32'000'000 ? 2 : particles >= 8'000'000 ? 3 : 5);
  }
}

void registerAll() {
  std::vector<BackendKind> backends{BackendKind::Cpu};
  if (cudaAvailable()) backends.push_back(BackendKind::Cuda);
  const FrameCase rfa{.mesh = "rfa"};
  const FrameCase dragon{.mesh = "dragon", .particles = 60'000'000};
  const FrameCase bluntfin{.mesh = "bluntfin", .particles = 60'000'000};
  const FrameCase spx{.mesh = "spx", .width = 512, .height = 512, .particles = 1'000'000};
  for (const BackendKind backend : backends) {
    const std::string suffix(backendName(backend));
    const bool gpu = backend == BackendKind::Cuda;
    registerFrame("BM_Frame/rfa/" + suffix, rfa, backend);
    registerFrame("BM_Frame/dragon/" + suffix, dragon, backend);
    registerFrame("BM_Frame/bluntfin/" + suffix, bluntfin, backend);
    registerFrame("BM_Frame/spx/" + suffix, spx, backend);
    FrameCase pre = rfa;
    pre.classification = Classification::Pre;
    registerFrame("BM_PreClassification/rfa/" + suffix, pre, backend);
    if (gpu) {
      // The image left in GPU memory (ImageMemory::Device): no download.
      for (FrameCase frameCase : {dragon, bluntfin}) {
        frameCase.imageOnDevice = true;
        registerFrame("BM_FrameDeviceImage/" + frameCase.mesh + "/" + suffix, frameCase, backend);
        frameCase.cameraOnly = true;
        registerFrame("BM_CameraMove/" + frameCase.mesh + "/" + suffix, frameCase, backend);
      }
    }
    // The in-situ frame, a field update then a frame, beside the camera-move
    // frame (its goal: at most 1.5x). The image stays where the backend has it.
    for (FrameCase frameCase : {dragon, bluntfin}) {
      frameCase.imageOnDevice = gpu;
      frameCase.fieldUpdate = true;
      registerFrame("BM_InSituFrame/" + frameCase.mesh + "/" + suffix, frameCase, backend);
#if PBVR_HAVE_CUDA
      if (gpu) {
        // The solver's arrays in GPU memory: nothing is uploaded.
        benchmark::RegisterBenchmark(
            ("BM_InSituDeviceFrame/" + frameCase.mesh + "/cuda").c_str(),
            [frameCase](benchmark::State& state) { renderInSituDevice(state, frameCase); })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->MinWarmUpTime(kGpuWarmUpSeconds)
            ->MinTime(kGpuMinTimeSeconds);
      }
#endif
    }
    // A TF transparent over the low part of the range: cells that stay below
    // it draw no candidates.
    for (const int percent : {0, 50, 90}) {
      FrameCase sweep = gpu ? dragon : rfa;
      sweep.transparent = percent / 100.0;
      sweep.imageOnDevice = gpu;  // the download would hide what the TF saves
      registerFrame(
          "BM_Transparent/" + sweep.mesh + "/" + suffix + "/percent:" + std::to_string(percent),
          sweep, backend);
      if (percent == 50) continue;
      // Without the stages' timing events (RenderSettings::stageTimes).
      FrameCase untimed = sweep;
      untimed.stageTimes = false;
      registerFrame("BM_TransparentUntimed/" + sweep.mesh + "/" + suffix +
                        "/percent:" + std::to_string(percent),
                    untimed, backend);
      // The same TF while a viewer turns the mesh: the counts are kept, so
      // the frame draws none.
      for (FrameCase moving : {sweep, untimed}) {
        moving.cameraOnly = true;
        registerFrame(std::string(moving.stageTimes ? "BM_TransparentCameraMove/"
                                                    : "BM_TransparentCameraMoveUntimed/") +
                          sweep.mesh + "/" + suffix + "/percent:" + std::to_string(percent),
                      moving, backend);
      }
    }
    for (const int level : {1, 2, 3, 4, 8}) {
      FrameCase sweep = gpu ? dragon : rfa;
      sweep.subpixelLevel = level;
      registerFrame(
          "BM_SubpixelLevel/" + sweep.mesh + "/" + suffix + "/level:" + std::to_string(level),
          sweep, backend);
    }
    const std::vector<std::uint64_t> millions =
        gpu ? std::vector<std::uint64_t>{1, 4, 16, 64, 256, 1024}
            : std::vector<std::uint64_t>{1, 4, 16, 64};
    for (const std::uint64_t m : millions) {
      FrameCase sweep = gpu ? dragon : rfa;
      sweep.particles = m * 1'000'000;
      registerFrame(
          "BM_ParticleCount/" + sweep.mesh + "/" + suffix + "/particles:" + std::to_string(m) + "M",
          sweep, backend);
    }
    if (gpu) {
      const std::pair<int, int> sizes[] = {
          {640, 480}, {1200, 800}, {1920, 1080}, {3840, 2160}, {7680, 4320}};
      for (const auto& [width, height] : sizes) {
        FrameCase sweep = dragon;
        sweep.width = width;
        sweep.height = height;
        sweep.imageOnDevice = true;
        registerFrame("BM_ImageSize/dragon/" + suffix + "/size:" + std::to_string(width) + "x" +
                          std::to_string(height),
                      sweep, backend);
      }
    }
  }
  benchmark::AddCustomContext("pbvr_cuda_available", cudaAvailable() ? "yes" : "no");
}

}  // namespace
}  // namespace pbvr

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  pbvr::registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
