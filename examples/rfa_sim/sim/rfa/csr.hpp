// A sparse symmetric matrix in compressed-row form (both triangles stored),
// the form the CPU (Eigen) and GPU (cuSPARSE) solvers both read.
#pragma once

#include <cstdint>
#include <vector>

namespace rfa {

struct CsrMatrix {
  std::int32_t rows = 0;
  std::vector<std::int32_t> rowStart;  // rows + 1
  std::vector<std::int32_t> columns;   // sorted within a row
  std::vector<double> values;
};

/// y = A x
void multiply(const CsrMatrix& a, const std::vector<double>& x, std::vector<double>& y);

}  // namespace rfa
