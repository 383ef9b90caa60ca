// pbvr reference: the emission-absorption integral along one ray.
//
// Input: the ray's segments through cells, each with the scalar linear in the
// ray parameter t, sorted by entry. The integrator splits them at the TF's
// breakpoints, so that opacity and colour are linear in t on each piece, and
// integrates front to back (README.md in this folder gives the method and its
// error bound):
//  * optical depth in closed form (extinction.hpp);
//  * the emission int rgb sigma T dt by parts, rgb(a) T(a) - rgb(b) T(b) +
//    rgb' int T dt, with int T dt by 16-point Gauss-Legendre on sub-pieces of
//    optical depth <= kMaxPieceDepth (opacity-correct mode: also with 1 - alpha
//    varying by at most a factor kMaxOpacityRatio);
//  * where cells overlap, the summed extinction, and the emission sum_i rgb_i
//    sigma_i T by the same Gauss-Legendre rule directly;
//  * the ray stops once T < kStopTransmittance.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "reference/extinction.hpp"
#include "reference/reference_tf.hpp"

namespace pbvr::detail {

/// A ray's passage through one cell: the scalar runs linearly from s0 at t0 to
/// s1 at t1 (t0 < t1).
struct RaySegment {
  double t0, t1, s0, s1;
};

struct RayResult {
  std::array<double, 3> emission{};  // int rgb sigma T dt, without the background
  double transmittance = 1.0;        // T at the end of the ray
};

class RayIntegrator {
 public:
  static constexpr double kMaxPieceDepth = 0.1;
  static constexpr double kMaxOpacityRatio = 2.0;
  static constexpr double kStopTransmittance = 1e-12;
  /// Overlaps shorter than this times |t| are where a ray crosses a shared face
  /// and the two cells' planes rounded apart: the sliver goes to the cell entered
  /// first, as a gap of the same size goes to neither.
  static constexpr double kSliver = 1e-14;
  static constexpr int kNodes = 16;
  static constexpr int kMaxDepth = 64;

  /// `tf` must outlive the integrator. One integrator per thread (it keeps scratch).
  explicit RayIntegrator(const ReferenceTf& tf) : tf_(tf) {}

  /// `segments` sorted by t0.
  RayResult integrate(const Extinction& extinction, std::span<const RaySegment> segments);

 private:
  /// One cell's RGBA at the two ends of an interval; linear in t between.
  struct LinearRgba {
    Rgba64 at[2];
  };

  void integrateSingle(const RaySegment& segment, double a, double b);
  void integrateOverlap(std::span<const RaySegment> segments, double a, double b);
  void integrateInterval(double a, double b, std::span<const LinearRgba> cells, int depth);
  void integrateLeaf(double a, double h, std::span<const LinearRgba> cells, double depth);
  double positionAt(const RaySegment& segment, double t) const;

  const ReferenceTf& tf_;
  Extinction extinction_;
  double transmittance_ = 1.0;
  std::array<double, 3> emission_{};
  bool done_ = false;
  std::vector<std::size_t> active_;
  std::vector<double> cuts_;
  std::vector<LinearRgba> overlapCells_;
};

}  // namespace pbvr::detail
