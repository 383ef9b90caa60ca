#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rfa/arrhenius.hpp"
#include "rfa/assembly.hpp"
#include "rfa/model.hpp"

namespace rfa {

namespace {

constexpr double kZeroCelsius = 273.15;
constexpr double kHottest = kZeroCelsius + 150.0;  // far above boiling: the model has failed

}  // namespace

Simulation::Simulation(const Mesh& mesh, const Tissue& tissue, const Treatment& treatment,
                       LinearSolver& solver)
    : tissue_(tissue), treatment_(treatment), solver_(solver) {
  if (!(treatment.timeStep > 0.0)) {
    throw std::invalid_argument("rfa::Simulation: the time step must be > 0");
  }
  potential_ = solvePotential(mesh, tissue, treatment.voltage, solver);
  operators_ = assembleHeatOperators(mesh, tissue, potential_.jouleHeat);
  system_ = eliminateHeatSystem(operators_, tissue.bodyTemperature, treatment.timeStep);
  capacityWeight_ = rowSums(operators_.capacity);
  temperature_.assign(mesh.pointCount(), tissue.bodyTemperature);
  damage_.assign(mesh.pointCount(), 0.0);
}

void Simulation::step() {
  const double dt = treatment_.timeStep;
  multiply(system_.mass, temperature_, rhs_);
  for (std::size_t i = 0; i < rhs_.size(); ++i) rhs_[i] += system_.load[i];
  next_ = temperature_;  // the previous step is a close initial guess
  const SolveReport report =
      solver_.solve(system_.lhs, rhs_, next_, kHeatTolerance, kHeatMaxIterations);
  for (std::size_t i = 0; i < next_.size(); ++i) {
    const double t = next_[i];
    if (!(t >= kZeroCelsius && t <= kHottest)) {
      std::ostringstream what;
      what << "rfa::Simulation: non-physical temperature " << t - kZeroCelsius << " C at point "
           << i << " after " << (steps_ + 1) * dt
           << " s (allowed 0..150 C; the time step or the voltage is too large for the model)";
      throw std::runtime_error(what.str());
    }
  }
  // Trapezoid in time over the step's two temperatures.
  for (std::size_t i = 0; i < next_.size(); ++i) {
    damage_[i] +=
        0.5 *
        (damageIncrement(temperature_[i], dt, tissue_.frequencyFactor, tissue_.activationEnergy) +
         damageIncrement(next_[i], dt, tissue_.frequencyFactor, tissue_.activationEnergy));
  }
  accountEnergy(temperature_, next_);
  temperature_.swap(next_);
  lastSolve_ = report;
  ++steps_;
}

void Simulation::accountEnergy(const std::vector<double>& before,
                               const std::vector<double>& after) {
  const double dt = treatment_.timeStep;
  const double tb = tissue_.bodyTemperature;
  energy_.joule += dt * potential_.power;
  double stored = 0.0, perfused = 0.0;
  for (std::size_t i = 0; i < after.size(); ++i) {
    stored += capacityWeight_[i] * (after[i] - tb);
    perfused += operators_.perfusionWeight[i] * (after[i] - tb);
  }
  energy_.stored = stored;
  energy_.perfused += dt * perfused;
  // The unconstrained step's residual at a Dirichlet point is the heat that
  // flows in there: C (T_new - T_old) / dt + (K + P) T_new - load.
  double inflow = 0.0;
  for (const std::int32_t i : operators_.dirichletPoints) {
    double r = -operators_.load[i];
    const CsrMatrix& c = operators_.capacity;
    for (std::int32_t k = c.rowStart[i]; k < c.rowStart[i + 1]; ++k) {
      r += c.values[k] * (after[c.columns[k]] - before[c.columns[k]]) / dt;
    }
    const CsrMatrix& p = operators_.transport;
    for (std::int32_t k = p.rowStart[i]; k < p.rowStart[i + 1]; ++k) {
      r += p.values[k] * after[p.columns[k]];
    }
    inflow += r;
  }
  energy_.conductedOut -= dt * inflow;
}

double Simulation::time() const {
  return steps_ * treatment_.timeStep;
}
const std::vector<double>& Simulation::temperature() const {
  return temperature_;
}
const std::vector<double>& Simulation::damage() const {
  return damage_;
}
std::vector<double> Simulation::deathProbability() const {
  std::vector<double> p(damage_.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = rfa::deathProbability(damage_[i]);
  return p;
}
const Potential& Simulation::potential() const {
  return potential_;
}
const HeatSystem& Simulation::heatSystem() const {
  return system_;
}
const SolveReport& Simulation::lastSolve() const {
  return lastSolve_;
}

}  // namespace rfa
