#include "rfa/csr.hpp"

#include <stdexcept>
#include <string>

namespace rfa {

void multiply(const CsrMatrix& a, const std::vector<double>& x, std::vector<double>& y) {
  if (static_cast<std::int32_t>(x.size()) != a.rows) {
    throw std::invalid_argument("rfa::multiply: x has " + std::to_string(x.size()) +
                                " entries, the matrix " + std::to_string(a.rows) + " columns");
  }
  y.resize(x.size());
  for (std::int32_t i = 0; i < a.rows; ++i) {
    double sum = 0.0;
    for (std::int32_t k = a.rowStart[i]; k < a.rowStart[i + 1]; ++k) {
      sum += a.values[k] * x[a.columns[k]];
    }
    y[i] = sum;
  }
}

}  // namespace rfa
