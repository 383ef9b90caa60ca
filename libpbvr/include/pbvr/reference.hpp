// pbvr: the exact reference image of a PBVR density model.
//
// renderReference integrates the emission-absorption model that a PBVR frame
// estimates, along rays through the tet mesh, in double precision: the scalar
// is linear inside each tet, the TF is piecewise linear between its table
// entries, and each ray segment is split at the TF's breakpoints so that each
// piece is integrated to better than 1e-9 (reference/README.md says how).
//
// The model is the one RenderSettings::density selects (render_settings.hpp):
// extinction per unit ray length sigma(s, t) for the paper mode (which depends
// on the particle budget and the subpixel level) or the opacity-correct mode
// (which depends on unitDistance only). A particle's colour is the TF colour of
// its scalar, so a ray's colour is C = int rgb(s) sigma T dt + T_end * bg, with
// T the transmittance from the eye; a pixel averages raysPerSide^2 stratified
// rays over its area, as a PBVR pixel averages its subpixels. The image's alpha
// is 1 - mean(T_end): the expected fraction of subpixels a particle hits.
//
// The reference is the expected image of post-classification without depth
// enhancement or Gaussian smoothing: those change the image on purpose, and
// their effect is measured against it rather than modelled.
#pragma once

#include <cstdint>

#include "pbvr/camera.hpp"
#include "pbvr/image.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr {

struct ReferenceSettings {
  /// Rays per pixel: raysPerSide x raysPerSide strata, one jittered ray in each.
  int raysPerSide = 4;
  /// Seed of the jitter (a counter-based hash, so images do not depend on threads).
  std::uint64_t seed = 1;
  /// Worker threads, 0 = every core.
  int threads = 0;
};

struct ReferenceStats {
  std::uint64_t rays = 0;
  std::uint64_t segments = 0;  // ray-tet intersections integrated
  double ms = 0.0;
};

/// The reference image for exactly the scene, TF, camera and settings a
/// Renderer would use (size, subpixel level, density model, unit distance,
/// particle budget, background). Throws InvalidArgumentError for invalid
/// inputs (as Renderer::render does) and for a classification other than Post.
Image renderReference(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                      const RenderSettings& settings, const ReferenceSettings& reference = {},
                      ReferenceStats* stats = nullptr);

}  // namespace pbvr
