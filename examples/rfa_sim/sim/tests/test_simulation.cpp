// The time loop's contract with its callers (the GPU solver steps the same
// HeatSystem): the eliminated system's shape, and the errors step() throws.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rfa/eigen_cg.hpp"
#include "rfa/model.hpp"
#include "support/structured_box.hpp"

namespace rfa {
namespace {

Mesh boxWithElectrode() {
  Mesh mesh = test::structuredBox(6, 0.03);
  mesh.pointTags[mesh.pointCount() / 2] = kElectrode;  // the centre point
  return mesh;
}

TEST(Simulation, HeatSystemDirichletRowsAreIdentityWithEmptyMassRows) {
  const Mesh mesh = boxWithElectrode();
  const Tissue tissue = liverTissue();
  EigenCg solver;
  Simulation sim(mesh, tissue, Treatment{}, solver);
  const HeatSystem& s = sim.heatSystem();
  EXPECT_EQ(s.timeStep, Treatment{}.timeStep);
  std::vector<char> fixed(mesh.pointCount(), 0);
  for (const std::int32_t i : s.dirichletPoints) fixed[i] = 1;
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    EXPECT_EQ(fixed[i] != 0, (mesh.pointTags[i] & (kVessel | kOuter)) != 0);
    if (fixed[i]) {
      ASSERT_EQ(s.lhs.rowStart[i + 1] - s.lhs.rowStart[i], 1);
      EXPECT_EQ(s.lhs.columns[s.lhs.rowStart[i]], i);
      EXPECT_EQ(s.lhs.values[s.lhs.rowStart[i]], 1.0);
      EXPECT_EQ(s.mass.rowStart[i + 1], s.mass.rowStart[i]);
      EXPECT_EQ(s.load[i], tissue.bodyTemperature);
    }
  }
  // No free row refers to a Dirichlet column, in lhs or mass: both symmetric.
  for (const CsrMatrix* a : {&s.lhs, &s.mass}) {
    for (std::int32_t i = 0; i < a->rows; ++i) {
      for (std::int32_t k = a->rowStart[i]; k < a->rowStart[i + 1]; ++k) {
        if (!fixed[i]) {
          EXPECT_FALSE(fixed[a->columns[k]]);
        }
      }
    }
  }
  // T = T_b everywhere is a fixed point without Joule heat: the eliminated
  // columns went into the load correctly.
  Treatment off;
  off.voltage = 0.0;
  Simulation cold(mesh, tissue, off, solver);
  std::vector<double> rhs, lhsT;
  const std::vector<double> tb(mesh.pointCount(), tissue.bodyTemperature);
  multiply(cold.heatSystem().mass, tb, rhs);
  multiply(cold.heatSystem().lhs, tb, lhsT);
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    EXPECT_NEAR(rhs[i] + cold.heatSystem().load[i], lhsT[i], 1e-9 * std::abs(lhsT[i]));
  }
}

TEST(Simulation, OverheatingThrowsWithAClearMessage) {
  const Mesh mesh = boxWithElectrode();
  Treatment treatment;
  treatment.voltage = 200.0;
  EigenCg solver;
  Simulation sim(mesh, liverTissue(), treatment, solver);
  try {
    for (int i = 0; i < 100; ++i) sim.step();
    ADD_FAILURE() << "no error at 200 V";
  } catch (const SolverDivergedError&) {
    ADD_FAILURE() << "a solver error, not a temperature error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-physical temperature"), std::string::npos)
        << e.what();
  }
  // The failed step is not taken: the last temperatures are physical.
  for (const double t : sim.temperature()) EXPECT_LE(t, 273.15 + 150.0);
}

// A solver that returns NaN, and one that gives up, as a broken GPU might.
class BrokenSolver : public LinearSolver {
 public:
  explicit BrokenSolver(bool diverge) : diverge_(diverge) {}
  SolveReport solve(const CsrMatrix& a, const std::vector<double>& b, std::vector<double>& x,
                    double tol, int maxIterations) override {
    if (calls_++ == 0) return good_.solve(a, b, x, tol, maxIterations);  // the potential
    if (diverge_) throw SolverDivergedError("gave up");
    x.assign(b.size(), std::numeric_limits<double>::quiet_NaN());
    return {};
  }
  std::string name() const override { return "broken"; }

 private:
  EigenCg good_;
  bool diverge_;
  int calls_ = 0;
};

TEST(Simulation, NaNAndSolverFailuresSurface) {
  const Mesh mesh = boxWithElectrode();
  BrokenSolver nan(false), diverging(true);
  Simulation a(mesh, liverTissue(), Treatment{}, nan);
  EXPECT_THROW(a.step(), std::runtime_error);
  EXPECT_EQ(a.stepCount(), 0);
  Simulation b(mesh, liverTissue(), Treatment{}, diverging);
  EXPECT_THROW(b.step(), SolverDivergedError);
}

}  // namespace
}  // namespace rfa
