// pbvr reference: the transfer function in double precision, and the split of
// a ray segment at its breakpoints.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pbvr/transfer_function.hpp"

namespace pbvr::detail {

using Rgba64 = std::array<double, 4>;

/// The TF as the reference sees it: entries E_k at scalars
/// s_k = rangeMin + k (rangeMax - rangeMin) / (N - 1), linear between, clamped to
/// E_0 below and E_{N-1} above. Positions x(s) = (s - rangeMin) / step are used
/// throughout: breakpoints sit at the integers 0..N-1.
class ReferenceTf {
 public:
  /// `opacityLimit`: table opacities above it are treated as it (the
  /// opacity-correct mode's kMaxCorrectOpacity; 1 leaves them as they are).
  ReferenceTf(const TransferFunction& tf, float opacityLimit)
      : rangeMin_(tf.rangeMin()),
        step_((static_cast<double>(tf.rangeMax()) - static_cast<double>(tf.rangeMin())) /
              static_cast<double>(tf.table().size() - 1)) {
    entries_.reserve(tf.table().size());
    for (const Rgba& c : tf.table())
      entries_.push_back({c.r, c.g, c.b, std::min(c.a, opacityLimit)});
  }

  int size() const { return static_cast<int>(entries_.size()); }
  double position(double s) const { return (s - rangeMin_) / step_; }

  /// Index of the table interval holding positions near `x`: -1 below the
  /// range, N - 1 above it (both constant), else k with E_k .. E_{k+1}.
  int intervalAt(double x) const {
    if (!(x > 0.0)) return -1;
    const double last = static_cast<double>(size() - 1);
    if (x >= last) return size() - 1;
    return static_cast<int>(x);
  }

  /// RGBA at position x, by the linear formula of `interval` (so that values
  /// at a piece's two ends come from one formula even where rounding puts x a
  /// hair outside it).
  Rgba64 valueIn(int interval, double x) const {
    if (interval < 0) return entries_.front();
    if (interval >= size() - 1) return entries_.back();
    const Rgba64& lo = entries_[static_cast<std::size_t>(interval)];
    const Rgba64& hi = entries_[static_cast<std::size_t>(interval) + 1];
    const double f = x - interval;
    return {lo[0] + f * (hi[0] - lo[0]), lo[1] + f * (hi[1] - lo[1]), lo[2] + f * (hi[2] - lo[2]),
            lo[3] + f * (hi[3] - lo[3])};
  }

  Rgba64 value(double x) const { return valueIn(intervalAt(x), x); }

  /// Splits [t0, t1], on which the position runs linearly from x0 to x1, at every
  /// breakpoint strictly inside, and calls emit(ta, tb, rgbaAtTa, rgbaAtTb) for
  /// each piece in order of t: on each piece RGBA is linear in t.
  template <typename Emit>
  void forEachPiece(double t0, double t1, double x0, double x1, Emit&& emit) const {
    const double lo = std::min(x0, x1), hi = std::max(x0, x1);
    const double last = static_cast<double>(size() - 1);
    // Breakpoints k with lo < k < hi, limited to 0..N-1 (outside, the TF is
    // constant); clamped in double first, so that casting cannot overflow.
    const int kLow = static_cast<int>(std::clamp(std::floor(lo) + 1.0, 0.0, last + 1.0));
    const int kHigh = static_cast<int>(std::clamp(std::ceil(hi) - 1.0, -1.0, last));
    double ta = t0, xa = x0;
    const double dtdx = (x1 != x0) ? (t1 - t0) / (x1 - x0) : 0.0;
    const int count = kHigh >= kLow ? kHigh - kLow + 1 : 0;
    for (int i = 0; i < count; ++i) {
      const int k = x1 > x0 ? kLow + i : kHigh - i;
      const double tk = t0 + (k - x0) * dtdx;
      if (!(tk > ta && tk < t1)) continue;  // rounding put it outside
      emitPiece(ta, tk, xa, static_cast<double>(k), emit);
      ta = tk;
      xa = static_cast<double>(k);
    }
    emitPiece(ta, t1, xa, x1, emit);
  }

 private:
  template <typename Emit>
  void emitPiece(double ta, double tb, double xa, double xb, Emit& emit) const {
    const int interval = intervalAt(0.5 * (xa + xb));
    emit(ta, tb, valueIn(interval, xa), valueIn(interval, xb));
  }

  std::vector<Rgba64> entries_;
  double rangeMin_;
  double step_;
};

}  // namespace pbvr::detail
