// Test helpers of the stress suite (issue 21): what every stressed frame must
// satisfy, and the small pieces its scenes are made of.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/image.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr::test {

/// The index of the first pixel with a NaN or infinite channel, or one outside
/// [0, 1] (the image is RGB over a background in [0, 1] and a hit fraction),
/// else -1.
inline std::int64_t firstBadPixel(const Image& image) {
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const Rgba& p = image.pixels[i];
    for (const float c : {p.r, p.g, p.b, p.a})
      if (!(std::isfinite(c) && c >= 0.0f && c <= 1.0f)) return static_cast<std::int64_t>(i);
  }
  return -1;
}

/// Mean alpha: the fraction of subpixels a particle hit.
inline double coverage(const Image& image) {
  double sum = 0.0;
  for (const Rgba& p : image.pixels) sum += p.a;
  return image.pixels.empty() ? 0.0 : sum / static_cast<double>(image.pixels.size());
}

/// One colour and opacity at every scalar of [rangeMin, rangeMax].
inline TransferFunction uniformTf(Rgba color, float rangeMin = 0.0f, float rangeMax = 1.0f) {
  return TransferFunction(std::vector<Rgba>{color, color}, rangeMin, rangeMax);
}

/// A frame of `settings` with the camera framed on the scene's bounds.
inline Frame renderFramed(BackendKind backend, const Scene& scene, const TransferFunction& tf,
                          const RenderSettings& settings, double azimuth = 30.0,
                          double elevation = 20.0) {
  Renderer renderer(backend);
  const double aspect = static_cast<double>(settings.width) / settings.height;
  return renderer.render(scene, tf, Camera::frame(scene.bounds(), aspect, azimuth, elevation),
                         settings);
}

}  // namespace pbvr::test
