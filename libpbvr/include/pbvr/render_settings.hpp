// pbvr: per-frame rendering settings.
#pragma once

#include <cstdint>

#include "pbvr/color.hpp"
#include "pbvr/image.hpp"

namespace pbvr {

/// Where the transfer function is applied (seed, Section 3.2).
enum class Classification {
  /// Default. The scalar is interpolated at the particle, then the TF gives its
  /// colour and opacity.
  Post,
  /// The TF is applied at the vertices and the RGBA is interpolated.
  Pre,
  /// Particles carry the scalar; the TF is applied to each pixel's average
  /// scalar (emission still uses the interpolated scalar's opacity).
  Pixel,
};

/// How many particles a cell gets and which of them are kept
/// (docs/architecture.md, decision 7; docs/density-models.md).
enum class DensityModel {
  /// The seed's model (default): p_cell = V_cell / V_grid * p_max particles,
  /// each kept with probability alpha(s). Drawn as a Poisson count at
  /// p_cell * a (a the cell's largest opacity) kept with alpha(s) / a: the same
  /// kept particles without drawing those the TF rejects. Its expected
  /// image is the emission-absorption integral with extinction per unit ray
  /// length sigma = (p_max / V_grid) * alpha(s) * A_sub(z) * cos(theta), where
  /// A_sub(z) is the world area of one subpixel at view depth z and theta the
  /// angle between the ray and the view direction; it depends on l and p_max.
  Paper,
  /// The TF opacity is the opacity of a slab of thickness `unitDistance` (as
  /// VTK's ScalarOpacityUnitDistance): sigma = -ln(1 - alpha(s)) / d. The
  /// particle density is n = sigma / (A_sub(z) cos(theta)), realised as a
  /// Poisson process (Poisson counts at an upper-bound density per cell, then
  /// exact thinning), so the expected image is the standard volume rendering
  /// integral for any subpixel level. The count follows from the TF, the view
  /// and l; particleBudget caps it (FrameStats says when it binds).
  OpacityCorrect,
};

/// Opacity-correct mode: table opacities above this are treated as this
/// (sigma would be infinite at 1): at most -ln(1e-3) / d = 6.9 / d.
inline constexpr float kMaxCorrectOpacity = 0.999f;

/// Where a frame's image is delivered.
enum class ImageMemory {
  /// Default: frame.image.pixels, in host memory.
  Host,
  /// CUDA backend: the image stays in GPU memory, at Frame::devicePixels, and
  /// frame.image.pixels is left empty; this saves the download for a consumer
  /// on the GPU (a viewer, a compositor, a video encoder). The CPU backend
  /// renders into host memory either way.
  Device,
};

struct RenderSettings {
  int width = 512;
  int height = 512;
  /// Subpixel level l: each pixel holds l x l subpixels (1..16).
  int subpixelLevel = 3;
  /// Particle budget p_max: in paper mode the expected number of candidates
  /// with a fully opaque TF (fewer are drawn where the TF is transparent); in
  /// opacity-correct mode a cap. At most kMaxParticleBudget.
  std::uint64_t particleBudget = 1'000'000;
  DensityModel density = DensityModel::Paper;
  /// Opacity-correct mode: the length (world units) over which a TF opacity
  /// alpha is reached; > 0 and finite.
  double unitDistance = 1.0;
  /// Frame seed of the counter-based random numbers.
  std::uint64_t seed = 1;
  Classification classification = Classification::Post;
  Rgba background{0.0f, 0.0f, 0.0f, 1.0f};
  /// Depth enhancement: each subpixel's colour is attenuated by
  /// (1 - depthStrength * z), z in [0, 1] from the nearest to the farthest
  /// point of the mesh's bounding sphere.
  bool depthEnhancement = false;
  float depthStrength = 0.5f;
  /// 3x3 Gaussian (1 2 1 / 2 4 2 / 1 2 1, normalised) over the final image.
  bool gaussian = false;
  /// CPU backend: worker threads, 0 = every core, at most kMaxThreads.
  /// Images do not depend on it.
  int threads = 0;
  ImageMemory imageMemory = ImageMemory::Host;
  /// Time each stage into FrameStats::stageMs. The CUDA backend ends each
  /// stage with an event in its stream, which costs the GPU a few
  /// microseconds a frame (H100: 0.0537 -> 0.0492 ms for a Dragon-size frame
  /// with a TF 90% transparent, 0.458 -> 0.454 ms with a full one). With
  /// false, stageMs stays empty and only totalMs is measured.
  bool stageTimes = true;
  /// A part of the width x height image to render, or (width 0) all of it.
  /// The frame's image is then region.width x region.height and holds those
  /// pixels of the whole image, bit for bit (the budget, its cap included,
  /// is the whole image's), except at its edges with the Gaussian (clamped
  /// at the region's edges: give it a one-pixel margin). Cells that cannot
  /// reach the region draw no candidates, so a small region costs a part of
  /// a frame: progressive frames spent where the error is
  /// (StopRule::adaptive, docs/adaptive.md). Not for the keys of a part of a
  /// mesh (Renderer::renderKeys).
  PixelRect region{};

  /// 2^40 (about 1.1e12): far beyond any frame, and counts stay exact in double.
  static constexpr std::uint64_t kMaxParticleBudget = 1ull << 40;
  static constexpr int kMaxThreads = 1024;

  /// Throws InvalidArgumentError for a size <= 0 or above 32768, a subpixel
  /// level outside 1..16, a budget above kMaxParticleBudget, a thread count
  /// outside 0..kMaxThreads, a non-finite background, a depth strength
  /// outside [0, 1], or a region that is empty or not inside the image.
  void validate() const;
  /// The pixels a frame renders: `region`, or the whole image.
  PixelRect renderedRect() const {
    return region.width == 0 ? PixelRect{0, 0, width, height} : region;
  }

  bool operator==(const RenderSettings&) const = default;
};

}  // namespace pbvr
