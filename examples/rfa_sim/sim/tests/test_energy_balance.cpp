// The heat equation's energy balance: Joule input = stored + perfused +
// conducted out through the Dirichlet boundaries. The boundary flux is the
// unconstrained system's residual at the Dirichlet points, so for the
// discrete scheme the balance holds to the CG tolerance, whatever the mesh:
// it checks the assembly, the elimination and the solves together.
#include <gtest/gtest.h>

#include <cmath>

#include "rfa/eigen_cg.hpp"
#include "rfa/model.hpp"
#include "support/structured_box.hpp"

namespace rfa {
namespace {

TEST(EnergyBalance, JouleHeatIsStoredPerfusedOrConductedOut) {
  // A 4 cm cube: the points within 3 mm of the centre are the electrode, a
  // row of points along x, 8 mm from the centre in y, is a vessel.
  Mesh mesh = test::structuredBox(16, 0.04);
  const double h = 0.04 / 16;
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    const double* p = &mesh.points[3 * i];
    if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 0.003 * 0.003) mesh.pointTags[i] |= kElectrode;
    if (std::abs(p[1] - 0.0075) < 0.5 * h && std::abs(p[2]) < 0.5 * h) mesh.pointTags[i] |= kVessel;
  }
  const Tissue tissue = liverTissue();
  Treatment treatment;
  treatment.voltage = 8.0;
  treatment.timeStep = 2.0;
  EigenCg solver;
  Simulation sim(mesh, tissue, treatment, solver);
  for (int i = 0; i < 30; ++i) sim.step();

  const EnergyBalance& e = sim.energy();
  EXPECT_NEAR(e.joule, sim.potential().power * 60.0, 1e-9 * e.joule);
  // Each part is a sizeable share: the balance is not one term alone.
  EXPECT_GT(e.stored, 0.3 * e.joule);
  EXPECT_GT(e.perfused, 0.01 * e.joule);
  EXPECT_GT(e.conductedOut, 0.01 * e.joule);
  const double residual = e.joule - e.stored - e.perfused - e.conductedOut;
  // CG leaves |r| <= tol |b| per step, so the sum of r over the points,
  // the step's energy error over dt, is at most sqrt(n) tol |b|; |b| is
  // about the same every step (mass * T ~ rho c V T_b / dt dominates).
  const HeatSystem& s = sim.heatSystem();
  std::vector<double> b;
  multiply(s.mass, sim.temperature(), b);
  double bNorm = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) bNorm += (b[i] + s.load[i]) * (b[i] + s.load[i]);
  const double bound = 30 * treatment.timeStep * std::sqrt(double(mesh.pointCount())) *
                       kHeatTolerance * std::sqrt(bNorm);
  EXPECT_LT(std::abs(residual), bound);
  EXPECT_LT(std::abs(residual), 1e-4 * e.joule)
      << "joule " << e.joule << " stored " << e.stored << " perfused " << e.perfused << " out "
      << e.conductedOut;
  std::printf(
      "[ energy   ] joule %.4f J, stored %.4f, perfused %.4f, out %.4f, residual %.3g"
      " (bound %.3g)\n",
      e.joule, e.stored, e.perfused, e.conductedOut, residual, bound);
}

}  // namespace
}  // namespace rfa
