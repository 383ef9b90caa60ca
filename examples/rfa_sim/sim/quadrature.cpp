#include "rfa/quadrature.hpp"

#include <cmath>
#include <stdexcept>

#include "rfa/assembly.hpp"

namespace rfa {

namespace {

// Gauss-Legendre nodes and weights on [0, 1] by Newton's method on P_n.
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      const double step = p0 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    x[i] = 0.5 * (1.0 - z);
    w[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // 2 / ((1 - z^2) P_n'^2), halved for [0, 1]
  }
}

const std::vector<QuadraturePoint>& defaultRule() {
  static const std::vector<QuadraturePoint> rule = tetRule(4);
  return rule;
}

void position(const Mesh& mesh, std::int32_t tet, const QuadraturePoint& q, double* x) {
  x[0] = x[1] = x[2] = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double* p = &mesh.points[3 * static_cast<std::size_t>(mesh.tets[4 * tet + k])];
    for (int d = 0; d < 3; ++d) x[d] += q.barycentric[k] * p[d];
  }
}

}  // namespace

std::vector<QuadraturePoint> tetRule(int n) {
  if (n < 1) throw std::invalid_argument("rfa::tetRule: needs at least one point per direction");
  std::vector<double> x, w;
  gaussLegendre(n, x, w);
  // The Duffy map (u, v, w) -> (u, v (1 - u), w (1 - u)(1 - v)), Jacobian
  // (1 - u)^2 (1 - v), on the reference tet of volume 1/6.
  std::vector<QuadraturePoint> rule;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const double l1 = x[i];
        const double l2 = x[j] * (1.0 - x[i]);
        const double l3 = x[k] * (1.0 - x[i]) * (1.0 - x[j]);
        const double weight = 6.0 * w[i] * w[j] * w[k] * (1.0 - x[i]) * (1.0 - x[i]) * (1.0 - x[j]);
        rule.push_back({{1.0 - l1 - l2 - l3, l1, l2, l3}, weight});
      }
    }
  }
  return rule;
}

void addLoad(const Mesh& mesh, const SpaceFunction& f, std::vector<double>& b) {
  if (b.size() != static_cast<std::size_t>(mesh.pointCount())) {
    throw std::invalid_argument("rfa::addLoad: the load vector's size is not the point count");
  }
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const double volume = tetGradients(mesh, t).volume;
    for (const QuadraturePoint& q : defaultRule()) {
      double x[3];
      position(mesh, t, q, x);
      const double fw = volume * q.weight * f(x[0], x[1], x[2]);
      for (int k = 0; k < 4; ++k) b[mesh.tets[4 * t + k]] += fw * q.barycentric[k];
    }
  }
}

double l2Error(const Mesh& mesh, const std::vector<double>& u, const SpaceFunction& exact) {
  if (u.size() != static_cast<std::size_t>(mesh.pointCount())) {
    throw std::invalid_argument("rfa::l2Error: the field's size is not the point count");
  }
  double sum = 0.0;
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const double volume = tetGradients(mesh, t).volume;
    for (const QuadraturePoint& q : defaultRule()) {
      double x[3];
      position(mesh, t, q, x);
      double uh = 0.0;
      for (int k = 0; k < 4; ++k) uh += q.barycentric[k] * u[mesh.tets[4 * t + k]];
      const double e = uh - exact(x[0], x[1], x[2]);
      sum += volume * q.weight * e * e;
    }
  }
  return std::sqrt(sum);
}

}  // namespace rfa
