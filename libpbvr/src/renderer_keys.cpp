// pbvr: Renderer's frames of a part of a mesh, as subpixel keys
// (pbvr/keys.hpp), and superimposing keys into pixels.
#include <chrono>
#include <string>

#include "allocation_failure.hpp"
#include "backend.hpp"
#include "core/superimpose.hpp"
#include "cpu/parallel_for.hpp"
#include "frame_plan.hpp"
#include "huge_pages.hpp"
#include "pbvr/error.hpp"
#include "pbvr/renderer.hpp"

namespace pbvr {
namespace {

void requireHostScene(const Scene& scene, BackendKind kind) {
  if (scene.onDevice() && kind != BackendKind::Cuda)
    throw InvalidArgumentError(
        "the scene's arrays are in GPU memory: render it on the CUDA backend");
}

/// A part's keys cover the whole image: compositing and superimposeKeys
/// address them so.
void requireWholeImage(const RenderSettings& settings) {
  if (settings.region != PixelRect{})
    throw InvalidArgumentError(
        "a region (RenderSettings::region) is for whole frames, not for the keys of a part");
}

}  // namespace

CandidateSum Renderer::expectedCandidates(const Scene& scene, const TransferFunction& tf,
                                          const Camera& camera, const RenderSettings& settings,
                                          const DomainTotals& domain) {
  finishFrame();
  requireHostScene(scene, backend_->kind());
  requireWholeImage(settings);
  const detail::FramePlan plan = detail::makeFramePlan(scene, tf, camera, settings, &domain);
  const detail::Sum128 sum = backend_->expectedCandidateSum(scene, plan);
  return {sum.hi, sum.lo};
}

void Renderer::renderKeys(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                          const RenderSettings& settings, const DomainTotals& domain,
                          KeyFrame& keys) {
  finishFrame();
  const auto start = std::chrono::steady_clock::now();
  requireHostScene(scene, backend_->kind());
  requireWholeImage(settings);
  detail::FramePlan plan = detail::makeFramePlan(scene, tf, camera, settings, &domain);
  const std::uint64_t subpixels = plan.subpixelCount();
  // The keys take the host memory an image would.
  backend_->checkFrameMemory(plan, subpixels * sizeof(std::uint64_t));
  keys.width = settings.width;
  keys.height = settings.height;
  keys.level = settings.subpixelLevel;
  const auto tiles = static_cast<std::size_t>(keys.tilesX()) * keys.tilesY();
  detail::convertAllocationFailure(
      "the frame's " + std::to_string(subpixels) + " subpixel keys (" +
          std::to_string((subpixels * sizeof(std::uint64_t)) >> 20) + " MiB)",
      [&] {
        detail::resizeRewritten(keys.keys, subpixels);  // the backend writes every key
        keys.touched.assign(tiles, 0);
      });
  keys.stats = FrameStats{};
  backend_->renderKeys(scene, plan, keys);
  keys.stats.backend = std::string(backendName(backend_->kind()));
  keys.stats.cells = scene.cellCount();
  keys.stats.cellsSkipped = scene.check().degenerateCells;
  keys.stats.density = settings.density == DensityModel::OpacityCorrect ? "opacity" : "paper";
  keys.stats.totalMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void Renderer::superimposeKeys(const std::vector<std::uint64_t>& keys, const PixelRect& rect,
                               const Scene& scene, const TransferFunction& tf, const Camera& camera,
                               const RenderSettings& settings, Image& out) {
  const detail::FramePlan plan = detail::makeFramePlan(scene, tf, camera, settings);
  if (rect.x < 0 || rect.y < 0 || rect.width < 1 || rect.height < 1 ||
      rect.x + static_cast<std::int64_t>(rect.width) > settings.width ||
      rect.y + static_cast<std::int64_t>(rect.height) > settings.height)
    throw InvalidArgumentError(
        "the pixel rectangle " + std::to_string(rect.width) + "x" + std::to_string(rect.height) +
        " at (" + std::to_string(rect.x) + ", " + std::to_string(rect.y) + ") is not inside the " +
        std::to_string(settings.width) + "x" + std::to_string(settings.height) + " image");
  const auto level = static_cast<std::uint64_t>(settings.subpixelLevel);
  const std::uint64_t expected = static_cast<std::uint64_t>(rect.width) * level *
                                 static_cast<std::uint64_t>(rect.height) * level;
  if (keys.size() != expected)
    throw InvalidArgumentError("the rectangle's keys are " + std::to_string(keys.size()) +
                               ", not (width * l) * (height * l) = " + std::to_string(expected));
  detail::SuperimposeView view = plan.superimpose;
  view.tf = plan.tfView(plan.tfTable->data());
  view.width = rect.width;  // a pixel reads only its own subpixels
  view.height = rect.height;
  const int threads = detail::resolveThreadCount(settings.threads);
  const auto pixels = static_cast<std::size_t>(rect.width) * rect.height;
  std::vector<Rgba> unfiltered;
  std::vector<Rgba>& target = settings.gaussian ? unfiltered : out.pixels;
  detail::convertAllocationFailure(
      "the " + std::to_string(rect.width) + "x" + std::to_string(rect.height) + " image", [&] {
        detail::resizeRewritten(out.pixels, pixels);
        detail::resizeRewritten(target, pixels);
      });
  out.width = rect.width;
  out.height = rect.height;
  detail::parallelFor(threads, rect.height, 8, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t y = begin; y < end; ++y)
      for (int x = 0; x < rect.width; ++x)
        target[static_cast<std::size_t>(y) * rect.width + x] =
            detail::superimposePixel(keys.data(), view, x, static_cast<int>(y));
  });
  if (!settings.gaussian) return;
  detail::parallelFor(threads, rect.height, 8, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t y = begin; y < end; ++y)
      for (int x = 0; x < rect.width; ++x)
        out.pixels[static_cast<std::size_t>(y) * rect.width + x] = detail::gaussianPixel(
            unfiltered.data(), rect.width, rect.height, x, static_cast<int>(y));
  });
}

}  // namespace pbvr
