// The CPU linear solver: Eigen's preconditioned conjugate gradients on the
// full (both triangles) CsrMatrix.
#pragma once

#include <memory>

#include "rfa/linear_solver.hpp"

namespace rfa {

/// Diagonal (Jacobi) preconditioning is the default: on the default 55k-tet
/// liver mesh a heat step takes 10.6 iterations and 1.7 ms with it, 3.3
/// iterations but 1.8 to 2.3 ms with Eigen's incomplete Cholesky, whose
/// triangular solves cost more than the iterations they save (the heat
/// system is mass-dominated, so well conditioned). The potential, a pure
/// Laplacian solved once, takes 90 iterations (10 ms) against 30 (27 ms).
class EigenCg : public LinearSolver {
 public:
  enum class Preconditioner { Diagonal, IncompleteCholesky };
  explicit EigenCg(Preconditioner preconditioner = Preconditioner::Diagonal);
  ~EigenCg() override;
  EigenCg(const EigenCg&) = delete;
  EigenCg& operator=(const EigenCg&) = delete;

  /// The matrix and its preconditioner are kept while a later call passes a
  /// matrix with the same contents (the heat system's lhs, every time step).
  SolveReport solve(const CsrMatrix& a, const std::vector<double>& b, std::vector<double>& x,
                    double relativeTolerance, int maxIterations) override;
  std::string name() const override;

 private:
  struct State;  // Eigen's types stay out of this header
  Preconditioner preconditioner_;
  std::unique_ptr<State> state_;
};

}  // namespace rfa
