#include "pbvr/renderer.hpp"

#include <chrono>
#include <cstdint>
#include <string>

#include "allocation_failure.hpp"
#include "backend.hpp"
#include "cpu/system_memory.hpp"
#include "frame_plan.hpp"
#include "huge_pages.hpp"
#include "pbvr/config.hpp"
#include "pbvr/error.hpp"

namespace pbvr {

BackendKind parseBackendKind(std::string_view name) {
  if (name == "auto") return BackendKind::Auto;
  if (name == "cpu") return BackendKind::Cpu;
  if (name == "cuda") return BackendKind::Cuda;
  throw InvalidArgumentError("unknown backend '" + std::string(name) +
                             "' (choose auto, cpu or cuda)");
}

std::string_view backendName(BackendKind kind) {
  switch (kind) {
    case BackendKind::Auto:
      return "auto";
    case BackendKind::Cpu:
      return "cpu";
    case BackendKind::Cuda:
      return "cuda";
  }
  return "unknown";
}

void detail::Backend::checkFrameMemory(const detail::FramePlan& plan,
                                       std::uint64_t hostImageBytes) const {
  const std::uint64_t physical = detail::physicalMemoryBytes();
  if (physical > 0 && hostImageBytes > physical)
    throw OutOfMemoryError("the " + std::to_string(plan.width) + "x" + std::to_string(plan.height) +
                           " image (" + std::to_string(hostImageBytes >> 20) +
                           " MiB) needs more than the machine's " + std::to_string(physical >> 20) +
                           " MiB of host memory; lower the image size");
}

bool cudaCompiledIn() {
  return PBVR_HAVE_CUDA != 0;
}
bool cudaAvailable() {
  return cudaCompiledIn() && detail::cudaDeviceCount() > 0;
}
int cudaDeviceCount() {
  return detail::cudaDeviceCount();
}
void useCudaDevice(int device) {
  const int count = detail::cudaDeviceCount();
  if (device < 0 || device >= count)
    throw InvalidArgumentError("CUDA device " + std::to_string(device) + " does not exist (" +
                               std::to_string(count) + " present)");
  detail::setCudaDevice(device);
}

Image hostImage(const Frame& frame) {
  if (frame.devicePixels == nullptr) return frame.image;
  Image image(frame.image.width, frame.image.height);
  detail::copyFromDevice(frame.devicePixels, image.pixels.size(), image.pixels.data());
  return image;
}

Renderer::Renderer(BackendKind kind, void* cudaStream) {
  if (kind == BackendKind::Auto) {
    if (cudaAvailable()) {
      try {
        backend_ = detail::makeCudaBackend(cudaStream);
        return;
      } catch (const Error&) {
        // A GPU this build cannot use (another architecture, a broken driver):
        // Auto promises a working renderer, so it falls back to the CPU.
      }
    }
    kind = BackendKind::Cpu;
  }
  backend_ =
      kind == BackendKind::Cuda ? detail::makeCudaBackend(cudaStream) : detail::makeCpuBackend();
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

BackendKind Renderer::backend() const {
  return backend_->kind();
}

Frame Renderer::render(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                       const RenderSettings& settings) {
  Frame frame;
  render(scene, tf, camera, settings, frame);
  return frame;
}

void Renderer::render(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                      const RenderSettings& settings, Frame& frame) {
  renderAsync(scene, tf, camera, settings, frame, nullptr);
  finishFrame();
}

void Renderer::renderAsync(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                           const RenderSettings& settings, Frame& frame, void* waitEvent) {
  finishFrame();  // one frame in flight: the one before completes first
  const auto start = std::chrono::steady_clock::now();
  if (scene.onDevice() && backend_->kind() != BackendKind::Cuda)
    throw InvalidArgumentError(
        "the scene's arrays are in GPU memory: render it on the CUDA backend");
  detail::FramePlan plan = detail::makeFramePlan(scene, tf, camera, settings);
  // The CPU backend's memory is the host's.
  plan.imageOnHost =
      settings.imageMemory == ImageMemory::Host || backend_->kind() != BackendKind::Cuda;

  frame.stats = FrameStats{};
  frame.stats.backend = std::string(backendName(backend_->kind()));
  frame.stats.cells = scene.cellCount();
  frame.stats.cellsSkipped = scene.check().degenerateCells;
  frame.stats.density = settings.density == DensityModel::OpacityCorrect ? "opacity" : "paper";
  frame.image.width = plan.width;
  frame.image.height = plan.height;
  frame.devicePixels = nullptr;
  if (!plan.imageOnHost) {
    backend_->checkFrameMemory(plan, 0);
    frame.image.pixels.clear();
  } else {
    const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
    backend_->checkFrameMemory(plan, pixels * sizeof(Rgba));
    const auto image = [&] {
      return "the " + std::to_string(plan.width) + "x" + std::to_string(plan.height) + " image (" +
             std::to_string((pixels * sizeof(Rgba)) >> 20) + " MiB)";
    };
    detail::convertAllocationFailure(image, [&] {
      // Every backend writes every pixel.
      detail::resizeRewritten(frame.image.pixels, pixels);
    });
  }
  backend_->begin(scene, plan, frame, {waitEvent});
  pending_ = &frame;
  pendingStart_ = start;
}

bool Renderer::frameReady() {
  return pending_ == nullptr || backend_->ready();
}

void Renderer::finishFrame() {
  if (pending_ == nullptr) return;
  Frame& frame = *pending_;
  pending_ = nullptr;
  backend_->complete(frame);
  frame.stats.totalMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pendingStart_)
          .count();
}

}  // namespace pbvr
