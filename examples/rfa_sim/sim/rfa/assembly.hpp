// P1 finite-element building blocks on a Mesh: the model's potential and heat
// systems are assembled from these, and the verification tests assemble their
// manufactured problems from the same pieces.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "rfa/csr.hpp"
#include "rfa/mesh.hpp"

namespace rfa {

/// A tet's volume and the (constant) gradients of its four hat functions.
struct TetGradients {
  double volume = 0.0;        // positive, whatever the vertex order
  double signedVolume = 0.0;  // positive for a right-handed vertex order
  std::array<std::array<double, 3>, 4> gradient{};
};
TetGradients tetGradients(const Mesh& mesh, std::int32_t tet);

/// The point-to-point pattern of the tets (every pair sharing a tet, the
/// diagonal included), columns sorted, values zero.
CsrMatrix sparsityPattern(const Mesh& mesh);

/// a += the stiffness matrix of div(c grad u), c constant per tet:
/// a_ij += c V grad(phi_i) . grad(phi_j).
void addStiffness(const Mesh& mesh, const std::vector<double>& coefficientPerTet, CsrMatrix& a);
/// a += c times the consistent mass matrix: c V (1 + delta_ij) / 20.
void addMass(const Mesh& mesh, double coefficient, CsrMatrix& a);
/// b_i += the integral of f phi_i for f constant per tet: f V / 4.
void addLoad(const Mesh& mesh, const std::vector<double>& sourcePerTet, std::vector<double>& b);

/// Symmetric elimination of u = value at points: their rows and columns
/// become the identity's and b their value; the other rows' b loses the
/// eliminated columns times the values. Entries that become zero are removed
/// from the pattern.
void applyDirichlet(CsrMatrix& a, std::vector<double>& b, const std::vector<std::int32_t>& points,
                    const std::vector<double>& values);

/// The matrix's row sums: for a mass matrix, the integral of c phi_i.
std::vector<double> rowSums(const CsrMatrix& a);

/// Per-point volume-weighted averages of a per-tet field (a lumped L2
/// projection onto P1), e.g. Joule heat for display at the points.
std::vector<double> tetToPoints(const Mesh& mesh, const std::vector<double>& perTet);

}  // namespace rfa
