// Manufactured solutions on gmsh box meshes at four refinements: P1 elements
// converge in L2 at order 2, for the potential's elliptic problem and for the
// implicit Euler heat step. Errors are integrated with a 64-point rule per
// tet (rfa/quadrature.hpp), not at the points, where P1 can superconverge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rfa/assembly.hpp"
#include "rfa/eigen_cg.hpp"
#include "rfa/mesher.hpp"
#include "rfa/model.hpp"
#include "rfa/quadrature.hpp"

namespace rfa {
namespace {

constexpr double kSizes[] = {0.2, 0.14, 0.1, 0.07};

// The mean element size, (volume / tets)^(1/3): what the error goes with.
double meanSize(const Mesh& mesh) {
  double volume = 0.0;
  for (const double v : tetVolumes(mesh)) volume += v;
  return std::cbrt(volume / mesh.tetCount());
}

// The least-squares slope of log(error) over log(size).
double fittedOrder(const std::vector<double>& size, const std::vector<double>& error) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < size.size(); ++i) {
    mx += std::log(size[i]) / size.size();
    my += std::log(error[i]) / size.size();
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < size.size(); ++i) {
    sxy += (std::log(size[i]) - mx) * (std::log(error[i]) - my);
    sxx += (std::log(size[i]) - mx) * (std::log(size[i]) - mx);
  }
  return sxy / sxx;
}

void report(const char* what, const std::vector<double>& size, const std::vector<double>& error) {
  for (std::size_t i = 0; i < size.size(); ++i) {
    std::printf("[ %-8s ] h %.4f  L2 error %.4e\n", what, size[i], error[i]);
  }
  std::printf("[ %-8s ] fitted order %.3f\n", what, fittedOrder(size, error));
}

std::vector<std::int32_t> boundaryPoints(const Mesh& mesh) {
  std::vector<std::int32_t> points;
  for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
    if (mesh.pointTags[i] & kOuter) points.push_back(i);
  }
  return points;
}

TEST(Convergence, PotentialManufacturedSolutionIsSecondOrderInL2) {
  // -div(sigma grad u) = f with u = cos(x + 2y) e^z (Laplacian -4u), and u's
  // values on the whole boundary: nonzero Dirichlet data, eliminated as the
  // potential's are.
  const double sigma = 2.0;
  const SpaceFunction exact = [](double x, double y, double z) {
    return std::cos(x + 2 * y) * std::exp(z);
  };
  const SpaceFunction source = [&](double x, double y, double z) {
    return 4 * sigma * exact(x, y, z);
  };
  std::vector<double> size, error;
  for (const double h : kSizes) {
    const Mesh mesh = meshBox(1, 1, 1, h);
    CsrMatrix a = sparsityPattern(mesh);
    addStiffness(mesh, std::vector<double>(mesh.tetCount(), sigma), a);
    std::vector<double> b(mesh.pointCount(), 0.0);
    addLoad(mesh, source, b);
    const std::vector<std::int32_t> fixed = boundaryPoints(mesh);
    std::vector<double> values;
    for (const std::int32_t i : fixed) {
      values.push_back(exact(mesh.points[3 * i], mesh.points[3 * i + 1], mesh.points[3 * i + 2]));
    }
    applyDirichlet(a, b, fixed, values);
    EigenCg solver;
    std::vector<double> u;
    solver.solve(a, b, u, 1e-12, 10000);
    size.push_back(meanSize(mesh));
    error.push_back(l2Error(mesh, u, exact));
  }
  report("phi", size, error);
  EXPECT_NEAR(fittedOrder(size, error), 2.0, 0.2);
}

TEST(Convergence, HeatManufacturedSolutionIsSecondOrderInL2) {
  // rho c T_t = k lap T - P (T - T_b) + f with T = T_b + g(x) (1 + t),
  // g = sin(pi x) sin(pi y) sin(pi z): T = T_b on the boundary, and
  // implicit Euler is exact for a solution linear in time, so the error is
  // the space discretisation's alone.
  Tissue tissue = liverTissue();
  tissue.density = 1.0;
  tissue.heatCapacity = 1.0;
  tissue.thermalConductivity = 1.0;
  tissue.bloodDensity = 1.0;
  tissue.bloodHeatCapacity = 1.0;
  tissue.perfusionRate = 1.0;
  tissue.bodyTemperature = 1.0;
  const double pi = M_PI;
  const auto g = [pi](double x, double y, double z) {
    return std::sin(pi * x) * std::sin(pi * y) * std::sin(pi * z);
  };
  const double dt = 0.05;
  const int steps = 4;
  std::vector<double> size, error;
  for (const double h : kSizes) {
    const Mesh mesh = meshBox(1, 1, 1, h);
    const HeatSystem s =
        assembleHeatSystem(mesh, tissue, std::vector<double>(mesh.tetCount(), 0.0), dt);
    std::vector<double> t(mesh.pointCount());
    for (std::int32_t i = 0; i < mesh.pointCount(); ++i) {
      t[i] = 1.0 + g(mesh.points[3 * i], mesh.points[3 * i + 1], mesh.points[3 * i + 2]);
    }
    EigenCg solver;
    std::vector<double> rhs;
    for (int n = 1; n <= steps; ++n) {
      const double time = n * dt;
      const SpaceFunction source = [&](double x, double y, double z) {
        return g(x, y, z) * (1.0 + (3 * pi * pi + 1.0) * (1.0 + time));
      };
      std::vector<double> f(mesh.pointCount(), 0.0);
      addLoad(mesh, source, f);
      for (const std::int32_t i : s.dirichletPoints) f[i] = 0.0;
      multiply(s.mass, t, rhs);
      for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] += s.load[i] + f[i];
      solver.solve(s.lhs, rhs, t, 1e-12, 10000);
    }
    const double end = steps * dt;
    size.push_back(meanSize(mesh));
    error.push_back(l2Error(
        mesh, t, [&](double x, double y, double z) { return 1.0 + g(x, y, z) * (1.0 + end); }));
  }
  report("heat", size, error);
  EXPECT_NEAR(fittedOrder(size, error), 2.0, 0.2);
}

}  // namespace
}  // namespace rfa
