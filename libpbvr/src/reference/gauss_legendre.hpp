// pbvr reference: Gauss-Legendre quadrature nodes and weights.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

namespace pbvr::detail {

/// The n-point Gauss-Legendre rule mapped to [0, 1]: sum_k weight[k] * f(node[k])
/// integrates f over [0, 1], exactly for polynomials of degree <= 2n - 1. The
/// weights are positive and sum to 1.
template <int N>
struct GaussLegendre {
  std::array<double, N> node{};
  std::array<double, N> weight{};
};

/// Computed once by Newton's method on the Legendre polynomial in long double
/// (more reliable than typed-in constants: the test checks the degree of exactness).
template <int N>
const GaussLegendre<N>& gaussLegendre() {
  static const GaussLegendre<N> rule = [] {
    GaussLegendre<N> r;
    for (int i = 0; i < N; ++i) {
      long double x = std::cos(std::numbers::pi_v<long double> * (i + 0.75L) / (N + 0.5L));
      long double derivative = 1.0L;
      for (int iteration = 0; iteration < 100; ++iteration) {
        long double previous = 1.0L, current = x;
        for (int k = 2; k <= N; ++k) {
          const long double next = ((2 * k - 1) * x * current - (k - 1) * previous) / k;
          previous = current;
          current = next;
        }
        derivative = N * (x * current - previous) / (x * x - 1.0L);
        const long double step = current / derivative;
        x -= step;
        if (std::fabs(step) < 1e-19L) break;
      }
      const long double w = 2.0L / ((1.0L - x * x) * derivative * derivative);
      r.node[i] = static_cast<double>(0.5L * (1.0L - x));  // ascending in [0, 1]
      r.weight[i] = static_cast<double>(0.5L * w);
    }
    return r;
  }();
  return rule;
}

}  // namespace pbvr::detail
