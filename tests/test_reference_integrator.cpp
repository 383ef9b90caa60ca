// The reference renderer's per-ray math against closed forms and against an
// independent long-double ODE integration (support/ode_reference.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "pbvr/render_settings.hpp"
#include "pbvr/transfer_function.hpp"
#include "reference/extinction.hpp"
#include "reference/gauss_legendre.hpp"
#include "reference/ray_integrator.hpp"
#include "support/ode_reference.hpp"

namespace pbvr::detail {
namespace {

constexpr double kTolerance = 1e-9;  // what the issue asks
// What the method achieves on these cases (README.md in libpbvr/src/reference).
constexpr double kAchieved = 1e-12;

/// Everything one ray needs, once for the library and once for the ODE.
struct Ray {
  std::vector<Rgba> table;
  float rangeMin = 0.0f, rangeMax = 1.0f;
  Extinction extinction;
  std::vector<RaySegment> segments;

  RayResult integrate() const {
    const TransferFunction tf(table, rangeMin, rangeMax);
    const float limit =
        extinction.kind == ExtinctionKind::OpacityCorrect ? kMaxCorrectOpacity : 1.0f;
    const ReferenceTf referenceTf(tf, limit);
    RayIntegrator integrator(referenceTf);
    std::vector<RaySegment> sorted = segments;
    std::sort(sorted.begin(), sorted.end(),
              [](const RaySegment& a, const RaySegment& b) { return a.t0 < b.t0; });
    return integrator.integrate(extinction, sorted);
  }

  test::OdeResult ode() const {
    test::OdeMedium m;
    m.table = table;
    m.rangeMin = rangeMin;
    m.rangeMax = rangeMax;
    m.scale = extinction.scale;
    switch (extinction.kind) {
      case ExtinctionKind::PaperPerspective:
        m.kind = test::OdeMedium::PaperPerspective;
        break;
      case ExtinctionKind::PaperOrthographic:
        m.kind = test::OdeMedium::PaperOrthographic;
        break;
      case ExtinctionKind::OpacityCorrect:
        m.kind = test::OdeMedium::OpacityCorrect;
        m.opacityLimit = kMaxCorrectOpacity;
        break;
    }
    std::vector<test::OdeSegment> odeSegments;
    for (const RaySegment& s : segments) odeSegments.push_back({s.t0, s.t1, s.s0, s.s1});
    return test::odeIntegrate(m, odeSegments);
  }
};

double maxDifference(const RayResult& r, const test::OdeResult& o) {
  double worst = std::fabs(r.transmittance - static_cast<double>(o.transmittance));
  for (int c = 0; c < 3; ++c)
    worst = std::max(worst, std::fabs(r.emission[c] - static_cast<double>(o.emission[c])));
  return worst;
}

std::vector<Rgba> randomTable(int entries, float maxAlpha, std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Rgba> table(static_cast<std::size_t>(entries));
  for (Rgba& c : table) c = {unit(rng), unit(rng), unit(rng), maxAlpha * unit(rng)};
  return table;
}

TEST(ReferenceIntegrator, GaussLegendreIsExactToDegree31) {
  const GaussLegendre<16>& rule = gaussLegendre<16>();
  for (int degree = 0; degree <= 31; ++degree) {
    double sum = 0.0;
    for (int k = 0; k < 16; ++k) sum += rule.weight[k] * std::pow(rule.node[k], degree);
    EXPECT_NEAR(sum, 1.0 / (degree + 1), 4e-16) << "degree " << degree;
  }
  for (int k = 0; k < 16; ++k) EXPECT_GT(rule.weight[k], 0.0);
  EXPECT_TRUE(std::is_sorted(rule.node.begin(), rule.node.end()));
}

TEST(ReferenceIntegrator, MeanNegLogOneMinusMatchesLongDoubleQuadrature) {
  // The mean of -ln(1 - alpha) over [a0, a1] by 16-point Gauss-Legendre in long
  // double on pieces where 1 - alpha varies by at most 1.5x (the log's
  // singularity is then >= 5 half-widths away: error ~1e-30).
  const auto quadrature = [](long double a0, long double a1) {
    const GaussLegendre<16>& rule = gaussLegendre<16>();
    const long double lo = std::min(a0, a1), hi = std::max(a0, a1);
    long double sum = 0.0L;
    for (long double a = lo; a < hi;) {
      const long double b = std::min(hi, 1.0L - (1.0L - a) / 1.5L);
      for (int k = 0; k < 16; ++k)
        sum += (b - a) * rule.weight[k] * -std::log1p(-(a + (b - a) * rule.node[k]));
      a = b;
    }
    return sum / (hi - lo);
  };
  double worst = 0.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 0.999);
  for (int i = 0; i < 20000; ++i) {
    const double a0 = unit(rng);
    // Widths from 1e-4 to the whole range, on both sides of the switch at |r| = 1/4.
    const double width = std::pow(10.0, -4.0 + 4.0 * (i % 100) / 100.0);
    const double a1 = std::clamp(a0 + (i % 2 ? width : -width), 0.0, 0.999);
    if (a1 == a0) continue;
    const long double exact = quadrature(a0, a1);
    const double relative = std::fabs(meanNegLogOneMinus(a0, a1) - static_cast<double>(exact)) /
                            static_cast<double>(exact);
    worst = std::max(worst, relative);
  }
  std::printf("meanNegLogOneMinus: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, 1e-13);
  // The series side (|r| < 1/4) and the closed-form side meet continuously.
  const double am = 0.5, qm = 0.5;
  const double below = meanNegLogOneMinus(am - qm * (0.25 - 1e-15), am + qm * (0.25 - 1e-15));
  const double above = meanNegLogOneMinus(am - qm * (0.25 + 1e-15), am + qm * (0.25 + 1e-15));
  EXPECT_NEAR(below, above, 1e-15);
  // Tiny widths: the mean is -ln(1 - a) (and symmetric in its arguments).
  EXPECT_NEAR(meanNegLogOneMinus(0.3, 0.3 + 1e-12), -std::log1p(-0.3 - 0.5e-12), 1e-16);
  EXPECT_EQ(meanNegLogOneMinus(0.2, 0.7), meanNegLogOneMinus(0.7, 0.2));
  EXPECT_EQ(meanNegLogOneMinus(0.0, 0.0), 0.0);
}

TEST(ReferenceIntegrator, OpticalDepthOfPaperModeIsTheIntegralOfACubic) {
  // alpha from 0.2 at t = 3 to 0.6 at t = 5: int_3^5 (0.2 + 0.2 (t - 3)) t^2 dt.
  const Extinction e{ExtinctionKind::PaperPerspective, 1.5};
  const auto antiderivative = [](double t) {
    return 0.2 * (t * t * t * t / 4.0 - 2.0 * t * t * t / 3.0);
  };
  EXPECT_NEAR(opticalDepth(e, 3.0, 2.0, 0.2, 0.6, 1.0),
              1.5 * (antiderivative(5.0) - antiderivative(3.0)), 1e-13);
  EXPECT_NEAR(opticalDepth(e, 3.0, 2.0, 0.2, 0.6, 0.5),
              1.5 * (antiderivative(4.0) - antiderivative(3.0)), 1e-13);
  const Extinction o{ExtinctionKind::PaperOrthographic, 2.0};
  EXPECT_NEAR(opticalDepth(o, 3.0, 2.0, 0.2, 0.6, 1.0), 2.0 * 2.0 * 0.4, 1e-15);
}

TEST(ReferenceIntegrator, HomogeneousSlabOpacityCorrect) {
  // sigma = -ln(1 - alpha) / d, T = exp(-sigma L), colour = rgb (1 - T).
  Ray ray;
  ray.table = {{0.2f, 0.5f, 0.9f, 0.3f}, {0.2f, 0.5f, 0.9f, 0.3f}};
  const double d = 0.7, length = 1.3;
  ray.extinction = {ExtinctionKind::OpacityCorrect, 1.0 / d};
  ray.segments = {{2.0, 2.0 + length, 0.4, 0.4}};
  const RayResult r = ray.integrate();
  const double sigma = -std::log(1.0 - static_cast<double>(0.3f)) / d;
  const double T = std::exp(-sigma * length);
  EXPECT_NEAR(r.transmittance, T, 1e-15);
  const float rgb[3] = {0.2f, 0.5f, 0.9f};
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.emission[c], rgb[c] * (1.0 - T), 1e-15);
}

TEST(ReferenceIntegrator, HomogeneousSlabSplitIntoCellsAndPaperMode) {
  // The same slab cut into 7 cells of unequal length, paper mode, orthographic:
  // sigma = rho alpha A_sub, and the cells' sum must not matter.
  Ray ray;
  ray.table = {{0.9f, 0.1f, 0.4f, 0.8f}, {0.9f, 0.1f, 0.4f, 0.8f}};
  const double scale = 0.37;
  ray.extinction = {ExtinctionKind::PaperOrthographic, scale};
  const double cuts[] = {1.0, 1.1, 1.5, 1.52, 2.0, 2.7, 2.71, 3.5};
  for (int i = 0; i < 7; ++i) ray.segments.push_back({cuts[i], cuts[i + 1], 0.5, 0.5});
  const RayResult r = ray.integrate();
  const double T = std::exp(-scale * static_cast<double>(0.8f) * 2.5);
  EXPECT_NEAR(r.transmittance, T, 1e-15);
  EXPECT_NEAR(r.emission[0], static_cast<double>(0.9f) * (1.0 - T), 1e-15);
}

TEST(ReferenceIntegrator, LinearRampAgreesWithTheOde) {
  // s linear along the ray, a 2-entry TF (no interior breakpoint) with ramps
  // in colour and opacity; both models.
  for (ExtinctionKind kind : {ExtinctionKind::OpacityCorrect, ExtinctionKind::PaperPerspective,
                              ExtinctionKind::PaperOrthographic}) {
    Ray ray;
    ray.table = {{1.0f, 0.0f, 0.2f, 0.05f}, {0.0f, 1.0f, 0.7f, 0.9f}};
    ray.extinction = {kind, kind == ExtinctionKind::PaperPerspective ? 0.02 : 0.8};
    ray.segments = {{2.0, 4.5, 0.1, 0.95}};
    const double error = maxDifference(ray.integrate(), ray.ode());
    EXPECT_LT(error, kAchieved) << "kind " << static_cast<int>(kind);
  }
}

TEST(ReferenceIntegrator, ClosedFormOfALinearOpacityRamp) {
  // Orthographic paper mode, alpha = s linear from 0 to 1 over [0, L], constant
  // colour: tau(L) = k L / 2, colour = rgb (1 - T).
  Ray ray;
  ray.table = {{0.6f, 0.6f, 0.6f, 0.0f}, {0.6f, 0.6f, 0.6f, 1.0f}};
  ray.extinction = {ExtinctionKind::PaperOrthographic, 3.0};
  ray.segments = {{0.0, 2.0, 0.0, 1.0}};
  const RayResult r = ray.integrate();
  const double T = std::exp(-3.0 * 2.0 / 2.0);
  EXPECT_NEAR(r.transmittance, T, 1e-15);
  EXPECT_NEAR(r.emission[1], static_cast<double>(0.6f) * (1.0 - T), 1e-15);
}

TEST(ReferenceIntegrator, ManyTfEntriesAgreeWithTheOde) {
  // Breakpoints inside the segments; the scalar also leaves the TF range (clamped).
  std::mt19937 rng(3);
  for (ExtinctionKind kind : {ExtinctionKind::OpacityCorrect, ExtinctionKind::PaperPerspective}) {
    Ray ray;
    ray.table = randomTable(33, 0.6f, rng);
    ray.rangeMin = -1.0f;
    ray.rangeMax = 2.0f;
    ray.extinction = {kind, kind == ExtinctionKind::PaperPerspective ? 0.05 : 1.0};
    ray.segments = {{1.0, 1.8, -1.5, 2.4}, {1.8, 2.0, 2.4, 0.3}, {2.5, 3.1, 0.3, 0.31}};
    const double error = maxDifference(ray.integrate(), ray.ode());
    EXPECT_LT(error, kAchieved) << "kind " << static_cast<int>(kind);
  }
}

TEST(ReferenceIntegrator, SteepOpacityNearTheLimitAgreesWithTheOde) {
  // alpha runs up to 1 (clamped to 0.999): -ln(1 - alpha) is steep where the
  // opacity-ratio rule bisects.
  Ray ray;
  ray.table = {{0.1f, 0.9f, 0.1f, 0.0f}, {0.9f, 0.1f, 0.3f, 1.0f}};
  ray.extinction = {ExtinctionKind::OpacityCorrect, 0.3};  // d = 3.3: T stays measurable
  ray.segments = {{1.0, 3.0, 0.0, 1.0}};
  const double error = maxDifference(ray.integrate(), ray.ode());
  EXPECT_LT(error, kAchieved);
}

TEST(ReferenceIntegrator, OverlappingCellsAddTheirExtinction) {
  std::mt19937 rng(11);
  for (ExtinctionKind kind : {ExtinctionKind::OpacityCorrect, ExtinctionKind::PaperPerspective}) {
    Ray ray;
    ray.table = randomTable(9, 0.5f, rng);
    ray.extinction = {kind, kind == ExtinctionKind::PaperPerspective ? 0.1 : 1.0};
    ray.segments = {{1.0, 2.0, 0.0, 1.0}, {1.5, 2.5, 0.9, 0.2}, {1.7, 1.9, 0.5, 0.5}};
    const double error = maxDifference(ray.integrate(), ray.ode());
    EXPECT_LT(error, kAchieved) << "kind " << static_cast<int>(kind);
  }
}

TEST(ReferenceIntegrator, RoundingSliverAtASharedFaceIsNotCountedTwice) {
  Ray ray;
  ray.table = {{1.0f, 1.0f, 1.0f, 0.5f}, {1.0f, 1.0f, 1.0f, 0.5f}};
  ray.extinction = {ExtinctionKind::OpacityCorrect, 1.0};
  ray.segments = {{1.0, 2.0 + 4e-16, 0.5, 0.5}, {2.0, 3.0, 0.5, 0.5}};
  const RayResult r = ray.integrate();
  EXPECT_NEAR(r.transmittance, std::exp(2.0 * std::log(1.0 - static_cast<double>(0.5f))), 1e-15);
}

TEST(ReferenceIntegrator, StopsOnceTheRayIsOpaque) {
  Ray ray;
  ray.table = {{0.25f, 0.5f, 0.75f, 0.9f}, {0.25f, 0.5f, 0.75f, 0.9f}};
  ray.extinction = {ExtinctionKind::OpacityCorrect, 10.0};
  ray.segments = {{1.0, 100.0, 0.5, 0.5}};
  const RayResult r = ray.integrate();
  EXPECT_LT(r.transmittance, RayIntegrator::kStopTransmittance);
  EXPECT_NEAR(r.emission[0], 0.25, 1e-12);
  EXPECT_NEAR(r.emission[2], 0.75, 1e-12);
}

TEST(ReferenceIntegrator, RandomRaysAgreeWithTheOdeWellBelowTheTolerance) {
  // The error bound, shown: random TFs (including opacities at the clamp),
  // random chains of cells with random linear scalars, both models.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    Ray ray;
    const int entries = 2 + static_cast<int>(unit(rng) * 30);
    ray.table = randomTable(entries, trial % 3 == 0 ? 1.0f : 0.4f, rng);
    const int kindIndex = trial % 3;
    const ExtinctionKind kind = kindIndex == 0   ? ExtinctionKind::OpacityCorrect
                                : kindIndex == 1 ? ExtinctionKind::PaperPerspective
                                                 : ExtinctionKind::PaperOrthographic;
    ray.extinction = {kind, kind == ExtinctionKind::PaperPerspective ? 0.05 + 0.2 * unit(rng)
                                                                     : 0.2 + 2.0 * unit(rng)};
    double t = 1.0 + 3.0 * unit(rng);
    double s = unit(rng);
    const int cells = 1 + static_cast<int>(unit(rng) * 8);
    for (int c = 0; c < cells; ++c) {
      const double length = 0.02 + 0.5 * unit(rng);
      const double next = unit(rng) * 1.2 - 0.1;
      ray.segments.push_back({t, t + length, s, next});
      t += length + (unit(rng) < 0.3 ? 0.2 * unit(rng) : 0.0);  // gaps now and then
      s = unit(rng) < 0.5 ? next : unit(rng);                   // jumps now and then
    }
    worst = std::max(worst, maxDifference(ray.integrate(), ray.ode()));
  }
  std::printf("random rays: worst |reference - ODE| = %.2e\n", worst);
  EXPECT_LT(worst, kAchieved);
  EXPECT_LT(worst, kTolerance);
}

}  // namespace
}  // namespace pbvr::detail
