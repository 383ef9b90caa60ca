// pbvr reference: renderReference, tile by tile.
//
// Each 16x16-pixel tile traces its raysPerSide^2 jittered rays per pixel
// against the cells binned to it (screen_bins.hpp), sorts each ray's segments
// by entry and integrates them (ray_integrator.hpp). Tiles write disjoint
// pixels and the jitter is a hash of (seed, pixel, stratum), so the image does
// not depend on the thread count.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <new>
#include <string>

#include "cpu/parallel_for.hpp"
#include "cpu/system_memory.hpp"
#include "frame_plan.hpp"
#include "pbvr/error.hpp"
#include "pbvr/reference.hpp"
#include "reference/ray_integrator.hpp"
#include "reference/reference_renderer.hpp"
#include "reference/screen_bins.hpp"

namespace pbvr::detail {
namespace {

constexpr int kTileSize = 16;

void validate(const TransferFunction& tf, const Camera& camera, const RenderSettings& settings,
              const ReferenceSettings& reference) {
  settings.validate();
  camera.validate();
  if (!(std::isfinite(tf.rangeMin()) && std::isfinite(tf.rangeMax()) &&
        tf.rangeMin() < tf.rangeMax()))
    throw InvalidArgumentError("transfer function range must be finite with min < max");
  if (tf.table().size() < 2) throw InvalidArgumentError("transfer function needs 2 entries");
  if (settings.classification != Classification::Post)
    throw InvalidArgumentError("the reference renderer integrates post-classification only");
  if (reference.raysPerSide < 1 || reference.raysPerSide > 64)
    throw InvalidArgumentError("reference rays per side must be in 1..64, got " +
                               std::to_string(reference.raysPerSide));
  if (reference.threads < 0 || reference.threads > RenderSettings::kMaxThreads)
    throw InvalidArgumentError("reference thread count must be in 0.." +
                               std::to_string(RenderSettings::kMaxThreads) + ", got " +
                               std::to_string(reference.threads));
}

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double unitDouble(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1p-53;
}

/// Extinction per unit length along one ray (render_settings.hpp, DensityModel).
struct ExtinctionModel {
  DensityModel density;
  bool orthographic;
  double perUnitDistance;  // opacity-correct: 1 / d
  double paperScale;       // paper: rho / (f l)^2, i.e. rho A_sub at depth 1 (or everywhere)

  Extinction forRay(const ViewRay& ray) const {
    if (density == DensityModel::OpacityCorrect)
      return {ExtinctionKind::OpacityCorrect, perUnitDistance};
    if (orthographic) return {ExtinctionKind::PaperOrthographic, paperScale};
    // rho alpha A_sub(z) cos(theta), z = t cos(theta): rho alpha t^2 cos^3 / (f l)^2.
    const double c = ray.cosTheta;
    return {ExtinctionKind::PaperPerspective, paperScale * c * c * c};
  }
};

struct FoundSegment {
  std::uint32_t ray;
  RaySegment segment;
};

/// Per-thread scratch, reused across tiles.
struct TileWork {
  std::vector<ViewRay> rays;
  std::vector<double> u, v;
  std::vector<FoundSegment> found;
  std::vector<std::uint32_t> offsets;
  std::vector<RaySegment> sorted;
};

struct Frame {
  const ViewRays& view;
  const VisibleCells& cells;
  const ScreenBins& bins;
  const ExtinctionModel& model;
  const RenderSettings& settings;
  int raysPerSide;
  std::uint64_t seed;
  ReferencePixels& image;
};

std::uint64_t renderTile(const Frame& f, std::int64_t tile, TileWork& w,
                         RayIntegrator& integrator) {
  const int n = f.raysPerSide, perPixel = n * n;
  const int width = f.settings.width, height = f.settings.height;
  const int x0 = static_cast<int>(tile % f.bins.tilesX) * kTileSize;
  const int y0 = static_cast<int>(tile / f.bins.tilesX) * kTileSize;
  const int x1 = std::min(width, x0 + kTileSize), y1 = std::min(height, y0 + kTileSize);
  const int tileWidth = x1 - x0;
  const std::size_t rayCount = static_cast<std::size_t>(tileWidth) * (y1 - y0) * perPixel;
  w.rays.resize(rayCount);
  w.u.resize(rayCount);
  w.v.resize(rayCount);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int stratum = 0; stratum < perPixel; ++stratum) {
        const auto [u, v] = referenceRayPosition(f.seed, width, x, y, n, stratum);
        const std::size_t k = (static_cast<std::size_t>(y - y0) * tileWidth + (x - x0)) * perPixel +
                              static_cast<std::size_t>(stratum);
        w.rays[k] = f.view.ray(u, v);
        w.u[k] = u;
        w.v[k] = v;
      }

  w.found.clear();
  for (std::int64_t i = f.bins.offsets[static_cast<std::size_t>(tile)];
       i < f.bins.offsets[static_cast<std::size_t>(tile) + 1]; ++i) {
    const std::size_t cell = static_cast<std::size_t>(f.bins.cells[static_cast<std::size_t>(i)]);
    const ScreenBox& box = f.cells.box[cell];
    const TetGeometry& geometry = f.cells.geometry[cell];
    const auto first = [](double lo, int limit) {
      return static_cast<int>(std::max(std::floor(lo), static_cast<double>(limit)));
    };
    const auto last = [](double hi, int limit) {
      return static_cast<int>(std::min(std::floor(hi), static_cast<double>(limit)));
    };
    const int bx0 = first(box.uMin, x0), bx1 = last(box.uMax, x1 - 1);
    const int by0 = first(box.vMin, y0), by1 = last(box.vMax, y1 - 1);
    for (int y = by0; y <= by1; ++y)
      for (int x = bx0; x <= bx1; ++x) {
        const std::size_t base =
            (static_cast<std::size_t>(y - y0) * tileWidth + (x - x0)) * perPixel;
        for (std::size_t k = base; k < base + perPixel; ++k) {
          if (w.u[k] < box.uMin || w.u[k] > box.uMax || w.v[k] < box.vMin || w.v[k] > box.vMax)
            continue;
          const ViewRay& ray = w.rays[k];
          RaySegment segment;
          if (intersectTet(geometry, ray.origin, ray.direction, ray.tNear, ray.tFar, &segment))
            w.found.push_back({static_cast<std::uint32_t>(k), segment});
        }
      }
  }

  // Counting sort by ray (stable, so the order stays that of the cell list),
  // then each ray's segments by entry.
  w.offsets.assign(rayCount + 1, 0);
  for (const FoundSegment& s : w.found) ++w.offsets[s.ray + 1];
  for (std::size_t k = 0; k < rayCount; ++k) w.offsets[k + 1] += w.offsets[k];
  w.sorted.resize(w.found.size());
  {
    std::vector<std::uint32_t> fill(w.offsets.begin(), w.offsets.end() - 1);
    for (const FoundSegment& s : w.found) w.sorted[fill[s.ray]++] = s.segment;
  }

  const Rgba& bg = f.settings.background;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      double r = 0.0, g = 0.0, b = 0.0, transmittance = 0.0;
      const std::size_t base = (static_cast<std::size_t>(y - y0) * tileWidth + (x - x0)) * perPixel;
      for (std::size_t k = base; k < base + perPixel; ++k) {
        const auto begin = w.sorted.begin() + w.offsets[k];
        const auto end = w.sorted.begin() + w.offsets[k + 1];
        std::sort(begin, end, [](const RaySegment& p, const RaySegment& q) {
          return p.t0 < q.t0 || (p.t0 == q.t0 && p.t1 < q.t1);
        });
        const RayResult result = integrator.integrate(
            f.model.forRay(w.rays[k]),
            {w.sorted.data() + w.offsets[k], static_cast<std::size_t>(end - begin)});
        r += result.emission[0] + result.transmittance * bg.r;
        g += result.emission[1] + result.transmittance * bg.g;
        b += result.emission[2] + result.transmittance * bg.b;
        transmittance += result.transmittance;
      }
      f.image.rgba[static_cast<std::size_t>(y) * width + x] = {
          r / perPixel, g / perPixel, b / perPixel, 1.0 - transmittance / perPixel};
    }
  return w.found.size();
}

}  // namespace

std::array<double, 2> referenceRayPosition(std::uint64_t seed, int width, int x, int y,
                                           int raysPerSide, int stratum) {
  const std::uint64_t pixel = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width) +
                              static_cast<std::uint64_t>(x);
  const std::uint64_t h =
      splitmix64(splitmix64(splitmix64(seed) + pixel) + static_cast<std::uint64_t>(stratum));
  return {x + (stratum % raysPerSide + unitDouble(h)) / raysPerSide,
          y + (stratum / raysPerSide + unitDouble(splitmix64(h))) / raysPerSide};
}

ReferencePixels renderReferencePixels(const Scene& scene, const TransferFunction& tf,
                                      const Camera& worldCamera, const RenderSettings& settings,
                                      const ReferenceSettings& reference, ReferenceStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  validate(tf, worldCamera, settings, reference);
  // The scene's float points are relative to its origin: so are the rays.
  const Camera camera = cameraInSceneFrame(worldCamera, scene);
  const int threads = resolveThreadCount(reference.threads);
  const ViewRays view(camera, settings.width, settings.height);
  const bool opacityCorrect = settings.density == DensityModel::OpacityCorrect;
  const ReferenceTf referenceTf(tf, opacityCorrect ? kMaxCorrectOpacity : 1.0f);
  const double focalSub = view.focal * settings.subpixelLevel;
  const ExtinctionModel model{
      settings.density, view.orthographic, 1.0 / settings.unitDistance,
      static_cast<double>(settings.particleBudget) / scene.totalVolume() / (focalSub * focalSub)};

  const VisibleCells cells =
      findVisibleCells(scene, view, settings.width, settings.height, threads);
  const ScreenBins bins = binCells(cells, settings.width, settings.height, kTileSize);
  ReferencePixels image;
  image.width = settings.width;
  image.height = settings.height;
  image.rgba.resize(static_cast<std::size_t>(settings.width) * settings.height);
  const Frame frame{view,           cells, bins, model, settings, reference.raysPerSide,
                    reference.seed, image};
  // One body per worker, pulling tiles from a shared counter, so that each
  // worker reuses its scratch across tiles.
  std::atomic<std::uint64_t> segments{0};
  std::atomic<std::int64_t> nextTile{0};
  const std::int64_t tiles = static_cast<std::int64_t>(bins.tilesX) * bins.tilesY;
  parallelFor(threads, threads, 1, [&](std::int64_t, std::int64_t) {
    TileWork work;
    RayIntegrator integrator(referenceTf);
    std::uint64_t found = 0;
    for (std::int64_t tile = nextTile++; tile < tiles; tile = nextTile++)
      found += renderTile(frame, tile, work, integrator);
    segments += found;
  });

  if (stats != nullptr) {
    stats->rays = static_cast<std::uint64_t>(settings.width) * settings.height *
                  reference.raysPerSide * reference.raysPerSide;
    stats->segments = segments;
    stats->ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

}  // namespace pbvr::detail

namespace pbvr {

namespace {

Image toImage(const detail::ReferencePixels& pixels) {
  Image image(pixels.width, pixels.height);
  for (std::size_t i = 0; i < pixels.rgba.size(); ++i) {
    const auto& p = pixels.rgba[i];
    image.pixels[i] = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]),
                       static_cast<float>(p[3])};
  }
  return image;
}

}  // namespace

Image renderReference(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                      const RenderSettings& settings, const ReferenceSettings& reference,
                      ReferenceStats* stats) {
  if (scene.onDevice())
    throw InvalidArgumentError(
        "the reference renderer reads host memory; this scene is on the GPU");
  // Pixels in double and in float; per-tile scratch and cell bins are small.
  const std::uint64_t bytes = static_cast<std::uint64_t>(settings.width) * settings.height *
                              (4 * sizeof(double) + sizeof(Rgba));
  const auto tooLarge = [&](const std::string& why) {
    return OutOfMemoryError("the " + std::to_string(settings.width) + "x" +
                            std::to_string(settings.height) + " reference image needs about " +
                            std::to_string(bytes >> 20) + " MiB of host memory for its pixels, " +
                            why + "; lower the image size");
  };
  // With overcommit, an allocation beyond physical memory may succeed and the
  // process be killed when the pixels are first written: refuse it first.
  const std::uint64_t physical = detail::physicalMemoryBytes();
  if (physical > 0 && bytes > physical)
    throw tooLarge("more than the machine's " + std::to_string(physical >> 20) + " MiB");
  try {
    const detail::ReferencePixels pixels =
        detail::renderReferencePixels(scene, tf, camera, settings, reference, stats);
    return toImage(pixels);
  } catch (const std::bad_alloc&) {
    throw tooLarge("which could not be allocated");
  }
}

}  // namespace pbvr
