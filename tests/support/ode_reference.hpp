// Test helpers: an independent reference for the emission-absorption integral
// along one ray, by fourth-order Runge-Kutta in long double on
//   dtau/dt = sigma(t),  dC/dt = sum_i rgb_i(t) sigma_i(t) exp(-tau),
// with sigma and rgb from a direct TF lookup in long double. It shares no code
// with libpbvr/src/reference: no closed forms and no Gauss-Legendre; only the
// step grid is aligned to the kinks (segment ends, TF entries), so that RK4
// keeps its order. The result is extrapolated from two step sizes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pbvr/color.hpp"

namespace pbvr::test {

struct OdeSegment {
  long double t0, t1, s0, s1;  // scalar linear in t on [t0, t1]
};

struct OdeMedium {
  std::vector<Rgba> table;
  long double rangeMin = 0.0L, rangeMax = 1.0L;
  enum Kind { PaperPerspective, PaperOrthographic, OpacityCorrect } kind = OpacityCorrect;
  /// Paper: sigma = scale * alpha * (t^2 if perspective); opacity: sigma = -ln(1 - alpha) * scale.
  long double scale = 1.0L;
  float opacityLimit = 1.0f;  // table alphas are clamped to this first
};

struct OdeResult {
  std::array<long double, 3> emission{};
  long double transmittance = 1.0L;
};

/// RGBA of the TF at scalar s: linear between entries, clamped at the ends.
inline std::array<long double, 4> odeLookup(const OdeMedium& m, long double s) {
  const int n = static_cast<int>(m.table.size());
  long double x = (s - m.rangeMin) / (m.rangeMax - m.rangeMin) * (n - 1);
  x = std::clamp(x, 0.0L, static_cast<long double>(n - 1));
  const int k = std::min(static_cast<int>(std::floor(x)), n - 2);
  const long double f = x - k;
  const Rgba& a = m.table[static_cast<std::size_t>(k)];
  const Rgba& b = m.table[static_cast<std::size_t>(k) + 1];
  const auto lerp = [&](float p, float q) {
    return static_cast<long double>(p) + f * (static_cast<long double>(q) - p);
  };
  return {lerp(a.r, b.r), lerp(a.g, b.g), lerp(a.b, b.b),
          lerp(std::min(a.a, m.opacityLimit), std::min(b.a, m.opacityLimit))};
}

/// One RK4 pass with steps of at most maxStep (shorter where -ln(1 - alpha) is steep).
inline OdeResult odeIntegrateOnce(const OdeMedium& m, const std::vector<OdeSegment>& segments,
                                  long double maxStep) {
  std::vector<long double> knots;
  const int n = static_cast<int>(m.table.size());
  for (const OdeSegment& seg : segments) {
    knots.push_back(seg.t0);
    knots.push_back(seg.t1);
    for (int k = 0; k < n; ++k) {
      const long double sk = m.rangeMin + (m.rangeMax - m.rangeMin) * k / (n - 1);
      if ((sk - seg.s0) * (sk - seg.s1) < 0.0L)
        knots.push_back(seg.t0 + (sk - seg.s0) / (seg.s1 - seg.s0) * (seg.t1 - seg.t0));
    }
  }
  std::sort(knots.begin(), knots.end());
  long double tau = 0.0L;
  std::array<long double, 3> c{};
  std::vector<const OdeSegment*> active;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const long double ka = knots[i], kb = knots[i + 1];
    if (!(kb > ka)) continue;
    active.clear();
    for (const OdeSegment& seg : segments)
      if (seg.t0 <= ka && seg.t1 >= kb) active.push_back(&seg);
    if (active.empty()) continue;
    const auto sample = [&](long double t, long double* sigma, std::array<long double, 3>* colour,
                            long double* steepness) {
      *sigma = 0.0L;
      *colour = {0.0L, 0.0L, 0.0L};
      if (steepness != nullptr) *steepness = 0.0L;
      for (const OdeSegment* seg : active) {
        const long double rate = (seg->s1 - seg->s0) / (seg->t1 - seg->t0);
        const long double s = seg->s0 + rate * (t - seg->t0);
        const std::array<long double, 4> rgba = odeLookup(m, s);
        long double sg;
        if (m.kind == OdeMedium::OpacityCorrect) {
          sg = -std::log1p(-rgba[3]) * m.scale;
          if (steepness != nullptr) {
            // |dsigma/dt| = |dalpha/dt| / (1 - alpha); dalpha/dt by a difference.
            const long double ds = 1e-6L * (1.0L + std::fabs(s));
            const long double dalpha =
                (odeLookup(m, s + ds)[3] - odeLookup(m, s - ds)[3]) / (2.0L * ds) * rate;
            *steepness += std::fabs(dalpha) / (1.0L - rgba[3]);
          }
        } else {
          sg = m.scale * rgba[3] * (m.kind == OdeMedium::PaperPerspective ? t * t : 1.0L);
        }
        *sigma += sg;
        for (int k = 0; k < 3; ++k) (*colour)[k] += rgba[k] * sg;
      }
    };
    long double t = ka;
    while (t < kb) {
      long double sigma, steep;
      std::array<long double, 3> colour;
      sample(t, &sigma, &colour, &steep);
      long double h = std::min(maxStep, kb - t);
      // Where -ln(1 - alpha) is steep, keep h |dsigma/dt| <= maxStep / 4 (a step
      // density that scales with maxStep, for the extrapolation below).
      if (steep > 0.0L) h = std::min(h, std::max(0.25L * maxStep / steep, (kb - ka) * 1e-7L));
      if (t + h > kb || kb - (t + h) < 1e-9L * h) h = kb - t;
      const long double mid = t + 0.5L * h;
      long double k[4] = {};
      std::array<long double, 3> e[4];
      k[0] = sigma;
      for (int j = 0; j < 3; ++j) e[0][j] = colour[j] * std::exp(-tau);
      sample(mid, &k[1], &e[1], nullptr);
      sample(t + h, &k[3], &e[3], nullptr);
      // dC/dt depends on tau only through exp(-tau): the RK4 stages.
      const long double tau2 = tau + 0.5L * h * k[0];
      const long double tau3 = tau + 0.5L * h * k[1];
      const long double tau4 = tau + h * k[1];
      e[2] = e[1];
      for (int j = 0; j < 3; ++j) {
        e[1][j] *= std::exp(-tau2);
        e[2][j] *= std::exp(-tau3);
        e[3][j] *= std::exp(-tau4);
      }
      tau += h / 6.0L * (k[0] + 4.0L * k[1] + k[3]);
      for (int j = 0; j < 3; ++j)
        c[j] += h / 6.0L * (e[0][j] + 2.0L * e[1][j] + 2.0L * e[2][j] + e[3][j]);
      t += h;
    }
  }
  return {c, std::exp(-tau)};
}

/// RK4 at maxStep and maxStep / 2, Richardson-extrapolated: the h^4 term of the
/// error cancels.
inline OdeResult odeIntegrate(const OdeMedium& m, const std::vector<OdeSegment>& segments,
                              long double maxStep = 1e-3L) {
  const OdeResult coarse = odeIntegrateOnce(m, segments, maxStep);
  const OdeResult fine = odeIntegrateOnce(m, segments, 0.5L * maxStep);
  OdeResult out;
  for (int k = 0; k < 3; ++k)
    out.emission[k] = (16.0L * fine.emission[k] - coarse.emission[k]) / 15.0L;
  out.transmittance = (16.0L * fine.transmittance - coarse.transmittance) / 15.0L;
  return out;
}

}  // namespace pbvr::test
