// The sparse matrix, the P1 element matrices and the Eigen solver.
#include <gtest/gtest.h>

#include <cmath>

#include "rfa/assembly.hpp"
#include "rfa/eigen_cg.hpp"
#include "support/structured_box.hpp"

namespace rfa {
namespace {

CsrMatrix tridiagonal(int n) {  // the 1D Laplacian plus the identity: SPD
  CsrMatrix a;
  a.rows = n;
  a.rowStart.push_back(0);
  for (int i = 0; i < n; ++i) {
    for (int j = i - 1; j <= i + 1; ++j) {
      if (j < 0 || j >= n) continue;
      a.columns.push_back(j);
      a.values.push_back(i == j ? 3.0 : -1.0);
    }
    a.rowStart.push_back(static_cast<std::int32_t>(a.columns.size()));
  }
  return a;
}

TEST(Csr, MultiplyMatchesDenseProduct) {
  const CsrMatrix a = tridiagonal(4);
  std::vector<double> y;
  multiply(a, {1, 2, 3, 4}, y);
  EXPECT_EQ(y, (std::vector<double>{1, 2, 3, 9}));
  EXPECT_THROW(multiply(a, {1, 2}, y), std::invalid_argument);
}

TEST(Assembly, ElementMatricesOfTheReferenceTet) {
  Mesh mesh;
  mesh.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  mesh.tets = {0, 1, 2, 3};
  mesh.pointTags.assign(4, 0);
  const TetGradients g = tetGradients(mesh, 0);
  EXPECT_DOUBLE_EQ(g.volume, 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(g.gradient[0][0], -1.0);
  EXPECT_DOUBLE_EQ(g.gradient[3][2], 1.0);

  CsrMatrix k = sparsityPattern(mesh);
  ASSERT_EQ(k.values.size(), 16u);
  addStiffness(mesh, {2.0}, k);
  EXPECT_DOUBLE_EQ(k.values[0], 2.0 * 3.0 / 6.0);                // (0,0): c V |(-1,-1,-1)|^2
  EXPECT_DOUBLE_EQ(k.values[1], -2.0 * 1.0 / 6.0);               // (0,1)
  EXPECT_DOUBLE_EQ(k.values[6], 0.0);                            // (1,2): orthogonal gradients
  for (const double s : rowSums(k)) EXPECT_NEAR(s, 0.0, 1e-15);  // constants in the kernel

  CsrMatrix m = sparsityPattern(mesh);
  addMass(mesh, 3.0, m);
  EXPECT_DOUBLE_EQ(m.values[0], 3.0 / 60.0);
  EXPECT_DOUBLE_EQ(m.values[1], 3.0 / 120.0);
  for (const double s : rowSums(m)) EXPECT_DOUBLE_EQ(s, 3.0 / 24.0);  // c V / 4
}

TEST(Assembly, MassOfAStructuredBoxSumsToItsVolume) {
  const Mesh mesh = test::structuredBox(4, 2.0);
  CsrMatrix m = sparsityPattern(mesh);
  addMass(mesh, 1.0, m);
  double total = 0.0;
  for (const double s : rowSums(m)) total += s;
  EXPECT_NEAR(total, 8.0, 1e-12);
}

TEST(Assembly, DirichletEliminationIsSymmetricAndKeepsTheSolution) {
  CsrMatrix a = tridiagonal(5);
  // The unconstrained solution of a x = b with x_0 = 1, x_4 = 2 fixed.
  std::vector<double> b = {0, 1, 1, 1, 0};
  applyDirichlet(a, b, {0, 4}, {1.0, 2.0});
  EXPECT_EQ(a.rowStart, (std::vector<std::int32_t>{0, 1, 3, 6, 8, 9}));
  EXPECT_EQ(b[0], 1.0);
  EXPECT_EQ(b[1], 2.0);  // 1 - (-1)(1)
  EXPECT_EQ(b[3], 3.0);  // 1 - (-1)(2)
  for (std::int32_t i = 0; i < a.rows; ++i) {
    for (std::int32_t k = a.rowStart[i]; k < a.rowStart[i + 1]; ++k) {
      const std::int32_t j = a.columns[k];
      bool found = false;
      for (std::int32_t l = a.rowStart[j]; l < a.rowStart[j + 1]; ++l) {
        found = found || (a.columns[l] == i && a.values[l] == a.values[k]);
      }
      EXPECT_TRUE(found) << i << "," << j;
    }
  }
}

TEST(EigenCg, BothPreconditionersSolveToTheTolerance) {
  const CsrMatrix a = tridiagonal(200);
  std::vector<double> b(200);
  for (int i = 0; i < 200; ++i) b[i] = std::sin(0.1 * i);
  for (const auto p :
       {EigenCg::Preconditioner::Diagonal, EigenCg::Preconditioner::IncompleteCholesky}) {
    EigenCg cg(p);
    std::vector<double> x;
    const SolveReport r = cg.solve(a, b, x, 1e-10, 1000);
    std::vector<double> ax;
    multiply(a, x, ax);
    double res = 0.0, bn = 0.0;
    for (int i = 0; i < 200; ++i) {
      res += (ax[i] - b[i]) * (ax[i] - b[i]);
      bn += b[i] * b[i];
    }
    EXPECT_NEAR(r.relativeResidual, std::sqrt(res / bn), 1e-14) << cg.name();
    EXPECT_LT(r.relativeResidual, 2e-10) << cg.name();
    EXPECT_GT(r.iterations, 0) << cg.name();
    // Again, from the solution: the kept preconditioner, no iteration needed.
    EXPECT_EQ(cg.solve(a, b, x, 1e-8, 1000).iterations, 0) << cg.name();
  }
}

TEST(EigenCg, TooFewIterationsThrowSolverDiverged) {
  const CsrMatrix a = tridiagonal(200);
  std::vector<double> b(200, 1.0), x;
  EigenCg cg;
  EXPECT_THROW(cg.solve(a, b, x, 1e-12, 2), SolverDivergedError);
}

}  // namespace
}  // namespace rfa
