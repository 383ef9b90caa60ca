// The CPU linear solver: Eigen's preconditioned conjugate gradients on the
// full (both triangles) CsrMatrix.
#pragma once

#include <memory>

#include "rfa/linear_solver.hpp"

namespace rfa {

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
