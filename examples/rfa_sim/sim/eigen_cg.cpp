#include "rfa/eigen_cg.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <tuple>

namespace rfa {

namespace {

using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, std::int32_t>;
using DiagonalCg = Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper>;
using IcCg = Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper,
                                      Eigen::IncompleteCholesky<double>>;

// FNV-1a over the matrix's arrays: a changed matrix (new pattern or values)
// gets a new preconditioner. One pass over the data, like one product.
std::uint64_t fingerprint(const CsrMatrix& a) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; i += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, p + i, std::min<std::size_t>(8, bytes - i));
      h = (h ^ word) * 1099511628211ull;
    }
  };
  mix(&a.rows, sizeof a.rows);
  mix(a.rowStart.data(), a.rowStart.size() * sizeof(std::int32_t));
  mix(a.columns.data(), a.columns.size() * sizeof(std::int32_t));
  mix(a.values.data(), a.values.size() * sizeof(double));
  return h;
}

}  // namespace

struct EigenCg::State {
  std::uint64_t key = 0;
  Matrix matrix;
  std::optional<DiagonalCg> diagonal;
  std::optional<IcCg> incomplete;
};

EigenCg::EigenCg(Preconditioner preconditioner) : preconditioner_(preconditioner) {}
EigenCg::~EigenCg() = default;

std::string EigenCg::name() const {
  return preconditioner_ == Preconditioner::Diagonal ? "Eigen CG (diagonal)"
                                                     : "Eigen CG (incomplete Cholesky)";
}

SolveReport EigenCg::solve(const CsrMatrix& a, const std::vector<double>& b, std::vector<double>& x,
                           double relativeTolerance, int maxIterations) {
  const auto n = static_cast<std::size_t>(a.rows);
  if (b.size() != n || (!x.empty() && x.size() != n) || a.rowStart.size() != n + 1) {
    throw std::invalid_argument("rfa::EigenCg: the matrix, b and x disagree in size");
  }
  if (x.empty()) x.assign(n, 0.0);
  const std::uint64_t key = fingerprint(a);
  if (!state_ || state_->key != key) {
    auto state = std::make_unique<State>();
    state->key = key;
    state->matrix =
        Eigen::Map<const Matrix>(a.rows, a.rows, static_cast<std::int32_t>(a.values.size()),
                                 a.rowStart.data(), a.columns.data(), a.values.data());
    if (preconditioner_ == Preconditioner::Diagonal) {
      state->diagonal.emplace(state->matrix);
    } else {
      state->incomplete.emplace(state->matrix);
      if (state->incomplete->info() != Eigen::Success) {
        throw SolverDivergedError("rfa::EigenCg: the incomplete Cholesky factorisation failed");
      }
    }
    state_ = std::move(state);
  }
  const Eigen::Map<const Eigen::VectorXd> rhs(b.data(), a.rows);
  Eigen::Map<Eigen::VectorXd> solution(x.data(), a.rows);
  const auto run = [&](auto& cg) {
    cg.setTolerance(relativeTolerance);
    cg.setMaxIterations(maxIterations);
    Eigen::VectorXd result = cg.solveWithGuess(rhs, solution);
    return std::make_tuple(std::move(result), static_cast<int>(cg.iterations()),
                           cg.info() == Eigen::Success);
  };
  const auto [result, iterations, converged] =
      state_->diagonal ? run(*state_->diagonal) : run(*state_->incomplete);
  const double bNorm = rhs.norm();
  SolveReport report;
  // Eigen leaves out the iteration that converges, and counts none both for
  // one iteration and for a guess that already solves: tell those apart.
  if (!converged) {
    report.iterations = iterations;
  } else if (iterations > 0) {
    report.iterations = iterations + 1;
  } else {
    const bool solvedAlready =
        (rhs - state_->matrix * solution).norm() <= relativeTolerance * bNorm;
    report.iterations = solvedAlready ? 0 : 1;
  }
  const double rNorm = (rhs - state_->matrix * result).norm();
  report.relativeResidual = bNorm > 0.0 ? rNorm / bNorm : rNorm;
  // Eigen judges convergence by its recursively updated residual; the
  // report gives the true one, which rounding makes slightly different.
  if (!converged || !result.allFinite()) {
    throw SolverDivergedError("rfa::EigenCg: CG stopped after " + std::to_string(iterations) +
                              " iterations at relative residual " +
                              std::to_string(report.relativeResidual) + " (tolerance " +
                              std::to_string(relativeTolerance) + ")");
  }
  solution = result;
  return report;
}

}  // namespace rfa
