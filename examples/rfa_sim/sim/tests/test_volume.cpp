// volumeAbove: the exact volume of a linear function's superlevel set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "rfa/model.hpp"
#include "support/structured_box.hpp"

namespace rfa {
namespace {

// The B-spline form of the same fraction for distinct values: the fraction
// below t is sum_i (t - f_i)_+^3 / prod_{j != i} (f_j - f_i).
double splineFractionAbove(const double f[4], double t) {
  double below = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (t <= f[i]) continue;
    double p = 1.0;
    for (int j = 0; j < 4; ++j) {
      if (j != i) p *= f[j] - f[i];
    }
    below += std::pow(t - f[i], 3) / p;
  }
  return 1.0 - below;
}

TEST(Volume, ReferenceTetClosedForms) {
  // The reference tet (volume 1/6) with f = x, x + y, x + y + z at its corners.
  const double x[4] = {0, 1, 0, 0};
  const double xy[4] = {0, 1, 1, 0};
  const double xyz[4] = {0, 1, 1, 1};
  for (const double t : {0.0, 0.1, 0.25, 0.5, 0.8, 0.999, 1.0}) {
    EXPECT_NEAR(fractionAbove(x, t), std::pow(1 - t, 3), 1e-14) << t;
    EXPECT_NEAR(fractionAbove(xy, t), 6 * (1.0 / 6 - t * t / 2 + t * t * t / 3), 1e-14) << t;
    EXPECT_NEAR(fractionAbove(xyz, t), 1 - t * t * t, 1e-14) << t;
  }
  const double constant[4] = {2, 2, 2, 2};
  EXPECT_EQ(fractionAbove(constant, 1.9), 1.0);
  EXPECT_EQ(fractionAbove(constant, 2.0), 0.0);
}

TEST(Volume, AgreesWithTheSplineFormForDistinctValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    double f[4] = {u(rng), u(rng), u(rng), u(rng)};
    double sorted[4] = {f[0], f[1], f[2], f[3]};
    std::sort(sorted, sorted + 4);
    if (sorted[1] - sorted[0] < 0.05 || sorted[2] - sorted[1] < 0.05 ||
        sorted[3] - sorted[2] < 0.05) {
      continue;  // the spline form cancels badly near ties
    }
    const double t = u(rng);
    EXPECT_NEAR(fractionAbove(f, t), splineFractionAbove(f, t), 1e-10);
  }
}

TEST(Volume, LinearFieldOverAMesh) {
  const Mesh mesh = test::structuredBox(5, 2.0);  // [-1, 1]^3
  std::vector<double> z(mesh.pointCount()), plane(mesh.pointCount());
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    z[i] = mesh.points[3 * i + 2];
    plane[i] = mesh.points[3 * i] + mesh.points[3 * i + 1] + mesh.points[3 * i + 2];
  }
  double total = 0.0;
  for (const double v : tetVolumes(mesh)) total += v;
  EXPECT_NEAR(total, 8.0, 1e-12);
  for (const double t : {-1.5, -0.77, 0.0, 0.3, 0.9}) {
    EXPECT_NEAR(volumeAbove(mesh, z, t), 4.0 * (1.0 - std::max(t, -1.0)), 1e-12) << t;
  }
  // x + y + z > 0 is half the cube by symmetry.
  EXPECT_NEAR(volumeAbove(mesh, plane, 0.0), 4.0, 1e-12);
  // x + y + z > 2: the corner tet at (1, 1, 1) of legs 1, volume 1/6.
  EXPECT_NEAR(volumeAbove(mesh, plane, 2.0), 1.0 / 6.0, 1e-12);
}

}  // namespace
}  // namespace rfa
