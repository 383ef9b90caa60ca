// pbvr: the plain data every particle of a frame reads, in the memory space
// of the backend that reads it: the transfer function's table, the camera
// reduced to floats, the modes. Passed to kernels by value.
#pragma once

#include <cstdint>

#include "core/hd.hpp"
#include "pbvr/color.hpp"

namespace pbvr::detail {

/// Classification modes for kernels (see pbvr::Classification): plain enums of
/// int, so that they index the tables of per-mode kernels and samplers.
enum ClassificationMode : int { kPost = 0, kPre = 1, kPixel = 2 };

/// Density models for kernels (see pbvr::DensityModel).
enum DensityMode : int { kPaperDensity = 0, kOpacityDensity = 1 };

/// A TF table in the memory space of the backend that reads it.
struct TfView {
  const Rgba* table = nullptr;
  int size = 0;  // >= 2
  float rangeMin = 0.0f;
  float scale = 1.0f;  // (size - 1) / (rangeMax - rangeMin)
};

/// The one place that turns a range into the table scale, so the host API
/// (TransferFunction::evaluate) and the kernels look up exactly alike.
PBVR_HD inline TfView makeTfView(const Rgba* table, int size, float rangeMin, float rangeMax) {
  const double scale = static_cast<double>(size - 1) /
                       (static_cast<double>(rangeMax) - static_cast<double>(rangeMin));
  return {table, size, rangeMin, static_cast<float>(scale)};
}

/// A camera reduced to what the kernels need, in float.
struct ProjectionView {
  float eye[3];
  float right[3], up[3], forward[3];  // orthonormal; forward points into the scene
  float nearPlane, farPlane;
  /// Perspective: subpixels per world unit at depth 1, (H*l / 2) / tan(fov / 2).
  /// Orthographic: subpixels per world unit, H*l / orthoHeight.
  float focal;
  float centerX, centerY;  // W*l / 2, H*l / 2: the whole image's centre
  /// The buffer: widthSub x heightSub subpixels from column windowX, row
  /// windowY of the whole image (RenderSettings::region; 0, 0, W*l, H*l for
  /// all of it). The window's origin is an integer held as a float, and a
  /// point's column is (centerX + x) - windowX: subtracting an integer below
  /// it from a float is exact, so a point lands in the same subpixel as in
  /// the whole image, shifted.
  float windowX, windowY;
  int widthSub, heightSub;
  int orthographic;  // 0 or 1
};

/// True when `v` renders a region, not the whole image.
PBVR_HD inline bool windowed(const ProjectionView& v) {
  return v.windowX != 0.0f || v.windowY != 0.0f || v.widthSub != 2.0f * v.centerX ||
         v.heightSub != 2.0f * v.centerY;
}

/// `v` with the whole image as its window. The per-cell bounds and the
/// budget are the whole image's whatever the region, so that a region's
/// cells draw the whole frame's candidates (its pixels are the whole frame's)
/// and frames of regions and of the whole image share one budget cache.
PBVR_HD inline ProjectionView wholeWindow(ProjectionView v) {
  v.windowX = v.windowY = 0.0f;
  v.widthSub = static_cast<int>(2.0f * v.centerX);
  v.heightSub = static_cast<int>(2.0f * v.centerY);
  return v;
}

/// What every particle of a frame shares.
struct ParticleFrame {
  std::uint64_t seed;
  TfView tf;
  ProjectionView projection;
  ClassificationMode classification;
  DensityMode density;
};

/// The modes as core/particle_math.inl's sampleLanes reads them: from the
/// frame at run time (FrameModes: the CUDA kernels and the scalar loop, which
/// inline it into per-mode code anyway), or fixed at compile time
/// (FixedModes), which folds the branches on them even where the compiler
/// keeps sampleLanes a call of its own.
struct FrameModes {
  ClassificationMode classification;
  DensityMode density;
};
template <ClassificationMode Classification, DensityMode Density>
struct FixedModes {
  static constexpr ClassificationMode classification = Classification;
  static constexpr DensityMode density = Density;
};

/// What a random number is drawn for: part of Philox's counter.
enum class RandomPurpose : std::uint32_t {
  Budget = 1,    // a cell's Poisson candidate count
  Particle = 2,  // position (3 numbers) and emission test (1 number)
};

/// The values at a cell's corners that a particle interpolates.
enum CornerValue : int {
  kCornerX,
  kCornerY,
  kCornerZ,
  kCornerScalar,
  kCornerRed,  // pre-classification: the TF's colour at the corner
  kCornerGreen,
  kCornerBlue,
  kCornerAlpha,
};

}  // namespace pbvr::detail
