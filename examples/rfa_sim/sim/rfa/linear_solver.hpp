// A preconditioned conjugate-gradient solve of a symmetric positive definite
// CsrMatrix: Eigen on the CPU (sim/), cuSPARSE on the GPU (app/).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "rfa/csr.hpp"

namespace rfa {

struct SolveReport {
  int iterations = 0;
  double relativeResidual = 0.0;  // |b - A x| / |b|
};

/// Thrown when CG does not reach the tolerance within its iterations.
class SolverDivergedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// Solves A x = b to |b - A x| <= relativeTolerance |b|, starting from x
  /// (resized to A's rows if empty). Throws SolverDivergedError.
  virtual SolveReport solve(const CsrMatrix& a, const std::vector<double>& b,
                            std::vector<double>& x, double relativeTolerance,
                            int maxIterations) = 0;
  virtual std::string name() const = 0;
};

}  // namespace rfa
