// pbvr: the renderer.
//
// Renderer renders a Scene with a transfer function, a camera and settings
// into a float RGBA image on one backend. A Renderer is not thread-safe (it
// keeps device buffers between frames); use one per thread.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include "pbvr/camera.hpp"
#include "pbvr/image.hpp"
#include "pbvr/keys.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/stats.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr {

enum class BackendKind { Auto, Cpu, Cuda };

/// "auto", "cpu", "cuda" -> BackendKind; throws InvalidArgumentError otherwise.
BackendKind parseBackendKind(std::string_view name);
std::string_view backendName(BackendKind kind);

/// True when the CUDA backend was compiled in.
bool cudaCompiledIn();
/// True when the CUDA backend was compiled in and a CUDA device is present.
bool cudaAvailable();
/// The CUDA devices this process sees (0 without CUDA or a device).
int cudaDeviceCount();
/// Makes `device` (0 .. cudaDeviceCount() - 1) the calling thread's CUDA
/// device: Renderers constructed after it, on this thread, render there (an
/// MPI rank takes its node-local rank modulo the count). InvalidArgumentError
/// for a device that does not exist.
void useCudaDevice(int device);

struct Frame {
  Image image;
  FrameStats stats;
  /// ImageMemory::Device on the CUDA backend: the image (width * height RGBA,
  /// row 0 at the top) in GPU memory owned by the renderer, valid until its
  /// next render call or its destruction; null otherwise.
  const Rgba* devicePixels = nullptr;
};

/// The frame's image in host memory: frame.image, or (ImageMemory::Device on
/// the CUDA backend) a copy of Frame::devicePixels, which must still be valid.
Image hostImage(const Frame& frame);

namespace detail {
class Backend;
}

class Renderer {
 public:
  /// Auto picks CUDA when a device exists and this build has code for it,
  /// else the CPU. Asking for Cuda when it is not available throws
  /// BackendUnavailableError.
  explicit Renderer(BackendKind kind = BackendKind::Auto) : Renderer(kind, nullptr) {}
  /// `cudaStream` (a cudaStream_t): the CUDA backend renders on the caller's
  /// stream, in its order and at its priority, instead of a stream of its
  /// own at the lowest priority. Ignored on the CPU.
  Renderer(BackendKind kind, void* cudaStream);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  /// The backend in use (never Auto).
  BackendKind backend() const;

  /// Renders one frame. Throws InvalidArgumentError for bad settings, camera or
  /// TF; on any error the renderer stays usable.
  Frame render(const Scene& scene, const TransferFunction& tf, const Camera& camera,
               const RenderSettings& settings);

  /// The same, into `frame`, reusing its image's memory when the size is
  /// unchanged: the way to render a stream of frames without reallocating.
  /// Invalid input throws before `frame` is touched; after a backend failure
  /// (out of memory, a CUDA error) its contents are unspecified.
  void render(const Scene& scene, const TransferFunction& tf, const Camera& camera,
              const RenderSettings& settings, Frame& frame);

  /// An asynchronous frame: on the CUDA backend it returns once the frame is
  /// enqueued, without waiting for the GPU (the CPU renders it before
  /// returning). `waitEvent` (a cudaEvent_t, or null): the frame starts on
  /// the GPU after it, e.g. after the solver's step that wrote the arrays.
  /// Until finishFrame() returns, the scene's arrays are read and `frame` is
  /// written; the next render call finishes the frame first. Invalid input
  /// throws before anything is enqueued.
  void renderAsync(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                   const RenderSettings& settings, Frame& frame, void* waitEvent = nullptr);
  // --- Frames of a part of a mesh, as keys (pbvr/keys.hpp; pbvr/mpi.hpp) ---

  /// Opacity-correct mode: this scene's share of the frame's expected
  /// candidates, exact; the sum over the parts is DomainTotals::
  /// expectedCandidates. The CPU backend keeps the bounds it computes for
  /// the renderKeys that follows. Throws as render does.
  CandidateSum expectedCandidates(const Scene& scene, const TransferFunction& tf,
                                  const Camera& camera, const RenderSettings& settings,
                                  const DomainTotals& domain);
  /// Renders the scene's subpixel keys into `keys` (no superimposing, no
  /// Gaussian), its cells given the means the whole mesh's frame gives them
  /// (`domain`); reuses its memory from frame to frame. Throws as render
  /// does, and InvalidArgumentError for a totalVolume that is not > 0.
  void renderKeys(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                  const RenderSettings& settings, const DomainTotals& domain, KeyFrame& keys);
  /// Superimposes the keys of the image's pixels `rect` ((rect.width * l) x
  /// (rect.height * l), row-major) into `out` (rect.width x rect.height), with
  /// the Gaussian when the settings ask for it, clamped at the rectangle's
  /// edges: a rectangle with a one-pixel margin inside the image, cropped,
  /// gives the whole image's pixels. On the host's threads, whatever the
  /// backend (the same core function both backends superimpose with).
  /// `scene` gives the depth range (Scene::domainBounds) and origin.
  void superimposeKeys(const std::vector<std::uint64_t>& keys, const PixelRect& rect,
                       const Scene& scene, const TransferFunction& tf, const Camera& camera,
                       const RenderSettings& settings, Image& out);

  /// True when no frame is in flight or the GPU has finished it (never waits).
  bool frameReady();
  /// Waits for the frame in flight and completes it (stats, host image).
  void finishFrame();

 private:
  std::unique_ptr<detail::Backend> backend_;
  Frame* pending_ = nullptr;  // the frame renderAsync enqueued
  std::chrono::steady_clock::time_point pendingStart_;
};

}  // namespace pbvr
