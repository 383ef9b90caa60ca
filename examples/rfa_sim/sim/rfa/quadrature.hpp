// Quadrature over the mesh's tets, for what a per-tet constant cannot
// represent: smooth sources of manufactured solutions and L2 errors against
// exact solutions (the verification tests).
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "rfa/mesh.hpp"

namespace rfa {

/// A function of position (x, y, z).
using SpaceFunction = std::function<double(double, double, double)>;

/// A point of a tet rule: barycentric coordinates and a weight; the weights
/// sum to 1, so the integral over a tet is V * sum(w f(x)).
struct QuadraturePoint {
  std::array<double, 4> barycentric;
  double weight;
};
/// Gauss-Legendre with n points per direction on the cube, collapsed onto the
/// tet (Duffy): n^3 points, exact for polynomials of degree 2n - 3 (the map's
/// Jacobian takes two of the 2n - 1 degrees Gauss-Legendre integrates exactly).
std::vector<QuadraturePoint> tetRule(int pointsPerDirection);

/// b_i += the integral of f phi_i (a 64-point rule per tet).
void addLoad(const Mesh& mesh, const SpaceFunction& f, std::vector<double>& b);

/// The L2 norm of (P1 interpolant of u) - exact (a 64-point rule per tet).
double l2Error(const Mesh& mesh, const std::vector<double>& u, const SpaceFunction& exact);

}  // namespace rfa
