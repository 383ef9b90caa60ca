#include <stdexcept>

#include "rfa/assembly.hpp"
#include "rfa/model.hpp"

namespace rfa {

HeatOperators assembleHeatOperators(const Mesh& mesh, const Tissue& tissue,
                                    const std::vector<double>& jouleHeat) {
  const std::int32_t n = mesh.pointCount();
  if (mesh.pointTags.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("rfa::assembleHeatSystem: the mesh has no tag for every point");
  }
  const double perfusion = tissue.bloodDensity * tissue.bloodHeatCapacity * tissue.perfusionRate;
  HeatOperators op;
  op.capacity = sparsityPattern(mesh);
  op.transport = op.capacity;
  addMass(mesh, tissue.density * tissue.heatCapacity, op.capacity);
  addStiffness(mesh, std::vector<double>(mesh.tetCount(), tissue.thermalConductivity),
               op.transport);
  CsrMatrix perfusionMass = sparsityPattern(mesh);
  addMass(mesh, perfusion, perfusionMass);
  for (std::size_t k = 0; k < op.transport.values.size(); ++k) {
    op.transport.values[k] += perfusionMass.values[k];
  }
  op.perfusionWeight = rowSums(perfusionMass);
  // The perfusion source rho_b c_b w_b T_b is constant, so its load is
  // T_b times the perfusion mass's row sums.
  op.load.assign(n, 0.0);
  addLoad(mesh, jouleHeat, op.load);
  for (std::int32_t i = 0; i < n; ++i) {
    op.load[i] += tissue.bodyTemperature * op.perfusionWeight[i];
  }
  for (std::int32_t i = 0; i < n; ++i) {
    if (mesh.pointTags[i] & (kVessel | kOuter)) op.dirichletPoints.push_back(i);
  }
  return op;
}

HeatSystem eliminateHeatSystem(const HeatOperators& op, double bodyTemperature, double timeStep) {
  if (!(timeStep > 0.0)) throw std::invalid_argument("rfa: the time step must be > 0");
  HeatSystem s;
  s.timeStep = timeStep;
  s.dirichletPoints = op.dirichletPoints;
  s.mass = op.capacity;
  for (double& v : s.mass.values) v /= timeStep;
  s.lhs = op.transport;
  for (std::size_t k = 0; k < s.lhs.values.size(); ++k) s.lhs.values[k] += s.mass.values[k];

  const std::vector<double> fixed(s.dirichletPoints.size(), bodyTemperature);
  s.load = op.load;
  applyDirichlet(s.lhs, s.load, s.dirichletPoints, fixed);
  // The mass matrix's Dirichlet columns move into the load the same way
  // (with the opposite sign: mass is on the right-hand side), and its
  // Dirichlet rows, the identity's after the elimination, are emptied.
  std::vector<double> massColumns(s.mass.rows, 0.0);
  applyDirichlet(s.mass, massColumns, s.dirichletPoints, fixed);
  std::vector<char> isFixed(s.mass.rows, 0);
  for (const std::int32_t i : s.dirichletPoints) isFixed[i] = 1;
  CsrMatrix& m = s.mass;
  std::int32_t out = 0, readStart = 0;
  for (std::int32_t i = 0; i < m.rows; ++i) {
    const std::int32_t readEnd = m.rowStart[i + 1];
    m.rowStart[i] = out;
    if (!isFixed[i]) {
      for (std::int32_t k = readStart; k < readEnd; ++k, ++out) {
        m.columns[out] = m.columns[k];
        m.values[out] = m.values[k];
      }
      s.load[i] -= massColumns[i];
    }
    readStart = readEnd;
  }
  m.rowStart[m.rows] = out;
  m.columns.resize(out);
  m.values.resize(out);
  return s;
}

HeatSystem assembleHeatSystem(const Mesh& mesh, const Tissue& tissue,
                              const std::vector<double>& jouleHeat, double timeStep) {
  return eliminateHeatSystem(assembleHeatOperators(mesh, tissue, jouleHeat), tissue.bodyTemperature,
                             timeStep);
}

}  // namespace rfa
