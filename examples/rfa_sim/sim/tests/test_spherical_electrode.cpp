// The potential of a spherical electrode r0 at V0 inside a grounded sphere
// r1: phi = V0 (1/r - 1/r1) / (1/r0 - 1/r1), power 4 pi sigma V0^2 /
// (1/r0 - 1/r1). Both spheres are meshed by flat triangles, so the error
// has a geometric part as well; both parts are O(h^2) in L2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rfa/eigen_cg.hpp"
#include "rfa/mesher.hpp"
#include "rfa/model.hpp"
#include "rfa/quadrature.hpp"

namespace rfa {
namespace {

struct ShellErrors {
  int tets;
  double l2Relative;   // the L2 error over the exact solution's L2 norm
  double maxAbsolute;  // at the points, over V0
  double powerRelative;
};

ShellErrors solveShell(double h) {
  const double r0 = 0.001, r1 = 0.01, v0 = 10.0;
  const Mesh mesh = meshSphericalShell(r0, r1, h, 6.0);
  const Tissue tissue = liverTissue();
  EigenCg solver;
  const Potential p = solvePotential(mesh, tissue, v0, solver, 1e-12);
  const auto exact = [&](double x, double y, double z) {
    const double r = std::sqrt(x * x + y * y + z * z);
    return v0 * (1 / r - 1 / r1) / (1 / r0 - 1 / r1);
  };
  ShellErrors e{mesh.tetCount(), 0, 0, 0};
  std::vector<double> zero(mesh.pointCount(), 0.0);
  e.l2Relative = l2Error(mesh, p.phi, exact) / l2Error(mesh, zero, exact);
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    const double* x = &mesh.points[3 * i];
    e.maxAbsolute = std::max(e.maxAbsolute, std::abs(p.phi[i] - exact(x[0], x[1], x[2])) / v0);
  }
  const double power = 4 * M_PI * tissue.electricalConductivity * v0 * v0 / (1 / r0 - 1 / r1);
  e.powerRelative = p.power / power - 1.0;
  std::printf("[ shell    ] h %.2e: %d tets, L2 %.3e, max %.3e of V0, power %+.3e\n", h, e.tets,
              e.l2Relative, e.maxAbsolute, e.powerRelative);
  return e;
}

TEST(SphericalElectrode, PotentialMatchesTheAnalyticSolution) {
  // h at the electrode of 0.4 and 0.2 times its radius, 6 times that at
  // the outer sphere. Measured: L2 4.96 % and 1.33 %, the largest point
  // error 5.3 % and 1.9 % of V0 (next to the electrode), the power 7.1 %
  // and 1.9 % too high (the discrete solution minimises the energy over a
  // subspace, so it overestimates it). The bounds are these with a margin
  // of about a fifth, and halving h must divide the errors by more than 3
  // (order 2 gives 4; measured 3.7 and 3.7).
  const ShellErrors coarse = solveShell(0.0004);
  const ShellErrors fine = solveShell(0.0002);
  EXPECT_LT(coarse.l2Relative, 0.06);
  EXPECT_LT(fine.l2Relative, 0.016);
  EXPECT_LT(fine.maxAbsolute, 0.023);
  EXPECT_GT(coarse.l2Relative / fine.l2Relative, 3.0);
  EXPECT_GT(fine.powerRelative, 0.0);
  EXPECT_LT(fine.powerRelative, 0.023);
  EXPECT_GT(coarse.powerRelative / fine.powerRelative, 3.0);
}

}  // namespace
}  // namespace rfa
