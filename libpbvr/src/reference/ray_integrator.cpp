#include "reference/ray_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/gauss_legendre.hpp"

namespace pbvr::detail {
namespace {

bool transparent(const Rgba64& a, const Rgba64& b) {
  return a[3] == 0.0 && b[3] == 0.0;  // no extinction, so no emission either
}

}  // namespace

double RayIntegrator::positionAt(const RaySegment& segment, double t) const {
  double s;
  if (t <= segment.t0)
    s = segment.s0;
  else if (t >= segment.t1)
    s = segment.s1;
  else
    s = segment.s0 + (segment.s1 - segment.s0) * ((t - segment.t0) / (segment.t1 - segment.t0));
  return tf_.position(s);
}

RayResult RayIntegrator::integrate(const Extinction& extinction,
                                   std::span<const RaySegment> segments) {
  extinction_ = extinction;
  transmittance_ = 1.0;
  emission_ = {0.0, 0.0, 0.0};
  done_ = false;
  active_.clear();
  // Sweep over the segments' end points: between two consecutive ones the set
  // of cells the ray is inside is constant (one cell, except where cells overlap).
  std::size_t next = 0;
  double t = 0.0;
  while (!done_) {
    if (active_.empty()) {
      if (next == segments.size()) break;
      t = segments[next].t0;
    }
    while (next < segments.size() && segments[next].t0 <= t) active_.push_back(next++);
    double end = std::numeric_limits<double>::infinity();
    for (std::size_t index : active_) end = std::min(end, segments[index].t1);
    if (next < segments.size()) end = std::min(end, segments[next].t0);
    if (end > t) {
      if (active_.size() == 1 || end - t <= kSliver * std::fabs(end))
        integrateSingle(segments[active_.front()], t, end);
      else
        integrateOverlap(segments, t, end);
    }
    t = end;
    std::erase_if(active_, [&](std::size_t index) { return segments[index].t1 <= end; });
  }
  return {emission_, transmittance_};
}

void RayIntegrator::integrateSingle(const RaySegment& segment, double a, double b) {
  tf_.forEachPiece(a, b, positionAt(segment, a), positionAt(segment, b),
                   [&](double ta, double tb, const Rgba64& ra, const Rgba64& rb) {
                     if (done_ || transparent(ra, rb)) return;
                     const LinearRgba cell{{ra, rb}};
                     integrateInterval(ta, tb, {&cell, 1}, 0);
                   });
}

void RayIntegrator::integrateOverlap(std::span<const RaySegment> segments, double a, double b) {
  // Cut [a, b] at every active cell's breakpoints, so that each cell's RGBA is
  // linear on each sub-interval.
  cuts_.assign({a, b});
  for (std::size_t index : active_)
    tf_.forEachPiece(a, b, positionAt(segments[index], a), positionAt(segments[index], b),
                     [&](double ta, double, const Rgba64&, const Rgba64&) {
                       if (ta > a) cuts_.push_back(ta);
                     });
  std::sort(cuts_.begin(), cuts_.end());
  cuts_.erase(std::unique(cuts_.begin(), cuts_.end()), cuts_.end());
  for (std::size_t i = 0; i + 1 < cuts_.size() && !done_; ++i) {
    const double c0 = cuts_[i], c1 = cuts_[i + 1];
    overlapCells_.clear();
    for (std::size_t index : active_) {
      const double x0 = positionAt(segments[index], c0), x1 = positionAt(segments[index], c1);
      const int interval = tf_.intervalAt(0.5 * (x0 + x1));
      const Rgba64 r0 = tf_.valueIn(interval, x0), r1 = tf_.valueIn(interval, x1);
      if (!transparent(r0, r1)) overlapCells_.push_back({{r0, r1}});
    }
    if (!overlapCells_.empty()) integrateInterval(c0, c1, overlapCells_, 0);
  }
}

void RayIntegrator::integrateInterval(double a, double b, std::span<const LinearRgba> cells,
                                      int depth) {
  if (done_) return;
  const double h = b - a;
  if (!(h > 0.0)) return;
  double opticalDepthAB = 0.0;
  bool split = false;
  for (const LinearRgba& cell : cells) {
    opticalDepthAB += opticalDepth(extinction_, a, h, cell.at[0][3], cell.at[1][3], 1.0);
    if (extinction_.kind == ExtinctionKind::OpacityCorrect) {
      const double q0 = 1.0 - cell.at[0][3], q1 = 1.0 - cell.at[1][3];
      if (std::max(q0, q1) > kMaxOpacityRatio * std::min(q0, q1)) split = true;
    }
  }
  if (opticalDepthAB > kMaxPieceDepth) split = true;
  const double mid = a + 0.5 * h;
  if (split && depth < kMaxDepth && mid > a && mid < b) {
    // Bisection: the halves' end values are the means (everything is linear).
    constexpr std::size_t kInline = 4;
    LinearRgba inlineHalves[2 * kInline];
    std::vector<LinearRgba> heapHalves;
    LinearRgba* halves = inlineHalves;
    if (cells.size() > kInline) {
      heapHalves.resize(2 * cells.size());
      halves = heapHalves.data();
    }
    const std::size_t n = cells.size();
    for (std::size_t i = 0; i < n; ++i) {
      Rgba64 middle;
      for (int c = 0; c < 4; ++c) middle[c] = 0.5 * (cells[i].at[0][c] + cells[i].at[1][c]);
      halves[i] = {{cells[i].at[0], middle}};
      halves[n + i] = {{middle, cells[i].at[1]}};
    }
    integrateInterval(a, mid, {halves, n}, depth + 1);
    integrateInterval(mid, b, {halves + n, n}, depth + 1);
    return;
  }
  integrateLeaf(a, h, cells, opticalDepthAB);
}

void RayIntegrator::integrateLeaf(double a, double h, std::span<const LinearRgba> cells,
                                  double depth) {
  const GaussLegendre<kNodes>& rule = gaussLegendre<kNodes>();
  const double ta = transmittance_;
  const double tb = ta * std::exp(-depth);
  if (cells.size() == 1) {
    // By parts: int rgb sigma T = rgb(a) T(a) - rgb(b) T(b) + rgb' int T, since
    // sigma T = -dT/dt and rgb is linear; only int T needs the quadrature.
    const Rgba64& r0 = cells[0].at[0];
    const Rgba64& r1 = cells[0].at[1];
    for (int c = 0; c < 3; ++c) emission_[c] += r0[c] * ta - r1[c] * tb;
    if (r0[0] != r1[0] || r0[1] != r1[1] || r0[2] != r1[2]) {
      double meanT = 0.0;
      for (int k = 0; k < kNodes; ++k)
        meanT +=
            rule.weight[k] * std::exp(-opticalDepth(extinction_, a, h, r0[3], r1[3], rule.node[k]));
      meanT *= ta;
      for (int c = 0; c < 3; ++c) emission_[c] += (r1[c] - r0[c]) * meanT;
    }
  } else {
    std::array<double, 3> sum{};
    for (int k = 0; k < kNodes; ++k) {
      const double lambda = rule.node[k];
      double tau = 0.0;
      for (const LinearRgba& cell : cells)
        tau += opticalDepth(extinction_, a, h, cell.at[0][3], cell.at[1][3], lambda);
      const double weight = rule.weight[k] * ta * std::exp(-tau);
      for (const LinearRgba& cell : cells) {
        const double alpha = cell.at[0][3] + lambda * (cell.at[1][3] - cell.at[0][3]);
        const double sigma = extinctionAt(extinction_, a + lambda * h, alpha);
        for (int c = 0; c < 3; ++c)
          sum[c] += weight * sigma * (cell.at[0][c] + lambda * (cell.at[1][c] - cell.at[0][c]));
      }
    }
    for (int c = 0; c < 3; ++c) emission_[c] += h * sum[c];
  }
  transmittance_ = tb;
  if (transmittance_ < kStopTransmittance) done_ = true;
}

}  // namespace pbvr::detail
