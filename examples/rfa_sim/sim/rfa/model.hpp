// The RFA model on a Mesh: the quasi-static potential, Joule heating, Pennes
// bioheat (implicit Euler) with the vessel as a heat sink, Arrhenius damage.
// P1 finite elements; one assembly for the CPU and GPU solvers.
#pragma once

#include <cstdint>
#include <vector>

#include "rfa/csr.hpp"
#include "rfa/linear_solver.hpp"
#include "rfa/mesh.hpp"
#include "rfa/parameters.hpp"

namespace rfa {

/// div(sigma grad phi) = 0, phi = voltage on kElectrode, 0 on kOuter.
struct Potential {
  std::vector<double> phi;        // V, per point
  std::vector<double> jouleHeat;  // Q = sigma |grad phi|^2, W/m^3, per tet (P1: constant)
  double power = 0.0;             // W: the integral of Q
  SolveReport solve;
};
Potential solvePotential(const Mesh& mesh, const Tissue& tissue, double voltage,
                         LinearSolver& solver, double relativeTolerance = 1e-10);

/// One implicit Euler step of Pennes' equation is the linear system
///   lhs * T_new = mass * T_old + load,
/// lhs = M/dt + K + rho_b c_b w_b M, mass = M/dt, load = the Joule and
/// perfusion sources; Dirichlet points (kVessel, kOuter at T_b) eliminated
/// symmetrically: their lhs rows and columns are the identity's, their mass
/// rows zero and their load the fixed temperature (other rows' load carries
/// the eliminated columns, of lhs and of mass: mass has no Dirichlet columns
/// either, so it stays symmetric; T_old holds T_b there). SPD, so CG solves it.
struct HeatSystem {
  CsrMatrix lhs;
  CsrMatrix mass;
  std::vector<double> load;
  std::vector<std::int32_t> dirichletPoints;
  double timeStep = 0.0;
};
HeatSystem assembleHeatSystem(const Mesh& mesh, const Tissue& tissue,
                              const std::vector<double>& jouleHeat, double timeStep);

/// The heat solve's CG settings, the same for the CPU and the GPU solvers:
/// |b - A x| <= 1e-9 |b| is about 1e-6 K in a temperature near 310 K.
constexpr double kHeatTolerance = 1e-9;
constexpr int kHeatMaxIterations = 2000;

/// The pieces of Pennes' equation before the Dirichlet elimination, kept for
/// the energy bookkeeping (assembleHeatSystem is built from them).
struct HeatOperators {
  CsrMatrix capacity;                         // rho c M
  CsrMatrix transport;                        // K + rho_b c_b w_b M: conduction and perfusion
  std::vector<double> load;                   // the integral of (Q + rho_b c_b w_b T_b) phi_i
  std::vector<double> perfusionWeight;        // the integral of rho_b c_b w_b phi_i
  std::vector<std::int32_t> dirichletPoints;  // kVessel or kOuter
};
HeatOperators assembleHeatOperators(const Mesh& mesh, const Tissue& tissue,
                                    const std::vector<double>& jouleHeat);
HeatSystem eliminateHeatSystem(const HeatOperators& operators, double bodyTemperature,
                               double timeStep);

/// Where the heat went since the start (T = T_b everywhere), in J. For the
/// discrete scheme joule = stored + perfused + conductedOut up to the CG
/// tolerance: conductedOut is the sum over Dirichlet points of the
/// unconstrained system's residual there (the discrete boundary flux).
struct EnergyBalance {
  double joule = 0.0;         // the time integral of the Joule power
  double stored = 0.0;        // the integral of rho c (T - T_b) now
  double perfused = 0.0;      // carried off by perfusion: rho_b c_b w_b (T - T_b)
  double conductedOut = 0.0;  // through the vessel wall and the outer boundary
};

/// Per-tet volumes (positive), m^3.
std::vector<double> tetVolumes(const Mesh& mesh);

/// The volume (m^3) where the P1 interpolant of a per-point field exceeds
/// threshold: exact per tet (the linear sublevel set's volume).
double volumeAbove(const Mesh& mesh, const std::vector<double>& field, double threshold);
/// The fraction of one tet where the linear function with vertex values
/// f[0..3] exceeds threshold (volumeAbove's kernel).
double fractionAbove(const double f[4], double threshold);

/// The CPU time loop: temperature (K) and damage per point.
class Simulation {
 public:
  Simulation(const Mesh& mesh, const Tissue& tissue, const Treatment& treatment,
             LinearSolver& solver);
  /// One time step: the heat solve, then the damage (trapezoid in time on
  /// the step's two temperatures). Throws SolverDivergedError, or
  /// std::runtime_error for a non-physical temperature (NaN, < 0 C, > 150 C).
  void step();
  double time() const;
  const std::vector<double>& temperature() const;  // K
  const std::vector<double>& damage() const;       // Omega
  std::vector<double> deathProbability() const;
  const Potential& potential() const;
  const HeatSystem& heatSystem() const;
  const SolveReport& lastSolve() const;
  const EnergyBalance& energy() const { return energy_; }
  int stepCount() const { return steps_; }

 private:
  void accountEnergy(const std::vector<double>& before, const std::vector<double>& after);

  Tissue tissue_;
  Treatment treatment_;
  LinearSolver& solver_;
  Potential potential_;
  HeatOperators operators_;
  HeatSystem system_;
  std::vector<double> capacityWeight_;  // the integral of rho c phi_i
  std::vector<double> temperature_;
  std::vector<double> damage_;
  std::vector<double> rhs_;
  std::vector<double> next_;
  int steps_ = 0;
  SolveReport lastSolve_;
  EnergyBalance energy_;
};

}  // namespace rfa
