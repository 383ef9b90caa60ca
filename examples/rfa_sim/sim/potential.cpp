#include <algorithm>
#include <stdexcept>
#include <string>

#include "rfa/assembly.hpp"
#include "rfa/model.hpp"

namespace rfa {

Potential solvePotential(const Mesh& mesh, const Tissue& tissue, double voltage,
                         LinearSolver& solver, double relativeTolerance) {
  const std::int32_t n = mesh.pointCount();
  if (mesh.pointTags.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("rfa::solvePotential: the mesh has no tag for every point");
  }
  // The electrode wins where it would touch the outer boundary: the tip
  // never reaches the block's faces in the RFA geometry.
  std::vector<std::int32_t> fixed;
  std::vector<double> values;
  bool electrode = false, ground = false;
  for (std::int32_t i = 0; i < n; ++i) {
    if (mesh.pointTags[i] & kElectrode) {
      fixed.push_back(i);
      values.push_back(voltage);
      electrode = true;
    } else if (mesh.pointTags[i] & kOuter) {
      fixed.push_back(i);
      values.push_back(0.0);
      ground = true;
    }
  }
  if (!electrode || !ground) {
    throw std::invalid_argument(
        "rfa::solvePotential: the mesh needs kElectrode and kOuter points (it has " +
        std::string(electrode ? "no kOuter" : "no kElectrode") + " points)");
  }
  CsrMatrix a = sparsityPattern(mesh);
  addStiffness(mesh, std::vector<double>(mesh.tetCount(), tissue.electricalConductivity), a);
  std::vector<double> b(n, 0.0);
  applyDirichlet(a, b, fixed, values);

  Potential p;
  p.phi.assign(n, 0.0);
  for (std::size_t k = 0; k < fixed.size(); ++k) p.phi[fixed[k]] = values[k];
  p.solve = solver.solve(a, b, p.phi, relativeTolerance, std::max<std::int32_t>(1000, n));

  // P1: grad phi is constant per tet, so is Q = sigma |grad phi|^2.
  p.jouleHeat.resize(mesh.tetCount());
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const TetGradients g = tetGradients(mesh, t);
    double grad[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 4; ++k) {
      for (int d = 0; d < 3; ++d) grad[d] += p.phi[mesh.tets[4 * t + k]] * g.gradient[k][d];
    }
    p.jouleHeat[t] =
        tissue.electricalConductivity * (grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]);
    p.power += p.jouleHeat[t] * g.volume;
  }
  return p;
}

}  // namespace rfa
