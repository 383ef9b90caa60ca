// pbvr: the interface between the renderer and its backends.
//
// The renderer validates the inputs and reduces them to a FramePlan of plain
// values; a backend runs the pipeline stages (budget, generation/projection,
// superimposing, Gaussian) over the shared core functions.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/budget.hpp"
#include "core/opacity_density.hpp"
#include "core/projection.hpp"
#include "core/superimpose.hpp"
#include "core/tf_lookup.hpp"
#include "cpu/simd_isa.hpp"
#include "pbvr/renderer.hpp"

namespace pbvr::detail {

struct FramePlan {
  int width = 0, height = 0, level = 1;
  std::uint64_t seed = 0;
  DensityMode density = kPaperDensity;
  /// A cell's expected candidates are V * bound * this (core/budget.hpp):
  /// p_max / V_grid in paper mode, f^2 / d in opacity-correct mode (where the
  /// total is capped at particleBudget).
  double candidatesPerBoundVolume = 0.0;
  std::uint64_t particleBudget = 0;
  /// A part of a mesh (Renderer::renderKeys): the whole mesh's expected
  /// candidates (128-bit fixed point), which the cap scales by instead of
  /// the scene's own.
  bool domainCandidates = false;
  Sum128 domainCandidateSum{};
  ClassificationMode classification = kPost;
  int threads = 0;
  bool gaussian = false;
  /// False when the image stays in the backend's (GPU) memory: Frame::devicePixels.
  bool imageOnHost = true;
  bool stageTimes = true;  // RenderSettings::stageTimes
  /// The TF table in host memory: the caller's, or (opacity-correct mode) a
  /// copy with opacities clamped to kMaxCorrectOpacity.
  const std::vector<Rgba>* tfTable = nullptr;
  std::shared_ptr<const std::vector<Rgba>> ownTable;
  float tfRangeMin = 0.0f;
  float tfRangeMax = 1.0f;
  ProjectionView projection{};
  SuperimposeView superimpose{};  // superimpose.tf.table: set by the backend

  std::uint64_t subpixelCount() const {
    return static_cast<std::uint64_t>(width) * level * static_cast<std::uint64_t>(height) * level;
  }
  /// The expected candidates the cap scales by: the whole mesh's when the
  /// plan has them, else `local` (the scene's).
  double capTotal(double local) const {
    return domainCandidates ? fixedTotal(domainCandidateSum.hi, domainCandidateSum.lo) : local;
  }
  /// The TF for kernels, reading `table` (the backend's copy of tfTable).
  TfView tfView(const Rgba* table) const {
    return makeTfView(table, static_cast<int>(tfTable->size()), tfRangeMin, tfRangeMax);
  }
};

/// What an asynchronous frame waits for before it starts on the GPU.
struct FrameOrder {
  void* waitEvent = nullptr;  // a cudaEvent_t the caller recorded, or null
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual BackendKind kind() const = 0;
  /// Renders into frame.image and fills the stage timings and particle counts.
  virtual void render(const Scene& scene, const FramePlan& plan, Frame& frame) = 0;
  /// An asynchronous frame: begin() enqueues it (the CUDA backend returns
  /// before the GPU has run it), ready() says whether it has finished,
  /// complete() waits for it and fills `frame`. The scene's arrays are read
  /// until then. By default (the CPU) begin() renders the whole frame.
  virtual void begin(const Scene& scene, const FramePlan& plan, Frame& frame,
                     const FrameOrder& /*order*/) {
    render(scene, plan, frame);
  }
  virtual bool ready() { return true; }
  /// Renders the frame's subpixel keys into `keys` (sized by the caller) and
  /// marks the tiles that hold one; fills keys.stats as render does.
  virtual void renderKeys(const Scene& scene, const FramePlan& plan, KeyFrame& keys) = 0;
  /// The exact sum of the scene's cells' expected candidates for the frame
  /// (core/budget.hpp). By default computed on the host's threads with the
  /// core functions (renderer.cpp); the CPU backend keeps the bounds it
  /// makes for the frame that follows.
  virtual Sum128 expectedCandidateSum(const Scene& scene, const FramePlan& plan);
  virtual void complete(Frame& /*frame*/) {}
  /// Throws OutOfMemoryError when the frame's largest arrays cannot fit. The
  /// renderer calls it before it allocates the host image of
  /// `hostImageBytes` (0 when the image stays on the device), so that a frame
  /// far beyond memory is refused before anything of it is allocated
  /// (docs/architecture.md, decision 11). By default it checks the image
  /// against the host's memory (renderer.cpp).
  virtual void checkFrameMemory(const FramePlan& plan, std::uint64_t hostImageBytes) const;
};

/// `passCandidates`: candidates the CPU backend bins per pass, 0 for its own
/// choice (tests pass small numbers to make several passes). `isa`: the
/// instruction set of its batched sampler, by default the widest this CPU
/// runs (tests force each one); InvalidArgumentError if this CPU cannot run it.
std::unique_ptr<Backend> makeCpuBackend(std::uint64_t passCandidates = 0,
                                        SimdIsa isa = widestSimdIsa());
/// Throws BackendUnavailableError when not compiled in or no device exists.
/// `stream`: a cudaStream_t to render on, or null for the backend's own.
std::unique_ptr<Backend> makeCudaBackend(void* stream = nullptr);
int cudaDeviceCount();
/// Where `pointer` points, as cudaPointerGetAttributes tells (host memory,
/// pinned or not, is Host; managed memory is Device). Host without CUDA.
/// `device` (when not null) receives the CUDA device of device memory.
enum class PointerMemory { Host, Device };
PointerMemory pointerMemory(const void* pointer, int* device = nullptr);
/// The calling thread's current CUDA device (0 without CUDA).
int currentCudaDevice();
/// cudaSetDevice (CudaError on failure); never called without a device.
void setCudaDevice(int device);
/// Copies `count` pixels from GPU memory (throws BackendUnavailableError without CUDA).
void copyFromDevice(const Rgba* device, std::size_t count, Rgba* host);

}  // namespace pbvr::detail
