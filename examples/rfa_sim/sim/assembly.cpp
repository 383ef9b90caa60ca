#include "rfa/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rfa {

namespace {

const double* point(const Mesh& mesh, std::int32_t tet, int corner) {
  return &mesh.points[3 * static_cast<std::size_t>(
                              mesh.tets[4 * static_cast<std::size_t>(tet) + corner])];
}

// The position of column j in row i; the pattern must hold it.
std::int32_t entry(const CsrMatrix& a, std::int32_t i, std::int32_t j) {
  const auto begin = a.columns.begin() + a.rowStart[i];
  const auto end = a.columns.begin() + a.rowStart[i + 1];
  const auto it = std::lower_bound(begin, end, j);
  if (it == end || *it != j) {
    throw std::logic_error("rfa: entry (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") is not in the sparsity pattern");
  }
  return static_cast<std::int32_t>(it - a.columns.begin());
}

void checkSize(const char* what, std::size_t got, std::size_t want) {
  if (got != want) {
    throw std::invalid_argument(std::string("rfa: ") + what + " has " + std::to_string(got) +
                                " entries, expected " + std::to_string(want));
  }
}

}  // namespace

TetGradients tetGradients(const Mesh& mesh, std::int32_t tet) {
  const double* p0 = point(mesh, tet, 0);
  double e[3][3];  // e[k] = p_{k+1} - p0, the columns of the map's Jacobian
  for (int k = 0; k < 3; ++k) {
    const double* p = point(mesh, tet, k + 1);
    for (int d = 0; d < 3; ++d) e[k][d] = p[d] - p0[d];
  }
  // Rows of the inverse Jacobian are the gradients of the barycentric
  // coordinates 1..3: cross products of the other two edges over the determinant.
  const auto cross = [](const double* a, const double* b, double* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  };
  double c[3][3];
  cross(e[1], e[2], c[0]);
  cross(e[2], e[0], c[1]);
  cross(e[0], e[1], c[2]);
  const double det = e[0][0] * c[0][0] + e[0][1] * c[0][1] + e[0][2] * c[0][2];
  if (det == 0.0 || !std::isfinite(det)) {
    throw std::invalid_argument("rfa: tet " + std::to_string(tet) + " is degenerate");
  }
  TetGradients g;
  g.signedVolume = det / 6.0;
  g.volume = std::abs(g.signedVolume);
  for (int d = 0; d < 3; ++d) {
    g.gradient[0][d] = 0.0;
    for (int k = 0; k < 3; ++k) {
      g.gradient[k + 1][d] = c[k][d] / det;
      g.gradient[0][d] -= g.gradient[k + 1][d];
    }
  }
  return g;
}

CsrMatrix sparsityPattern(const Mesh& mesh) {
  const std::int32_t n = mesh.pointCount();
  const std::int32_t cells = mesh.tetCount();
  // Point-to-tet adjacency, then each point's neighbours through its tets.
  std::vector<std::int32_t> tetStart(n + 1, 0);
  for (const std::int32_t v : mesh.tets) ++tetStart[v + 1];
  for (std::int32_t i = 0; i < n; ++i) tetStart[i + 1] += tetStart[i];
  std::vector<std::int32_t> tetsOf(tetStart[n]);
  std::vector<std::int32_t> fill(tetStart.begin(), tetStart.end() - 1);
  for (std::int32_t t = 0; t < cells; ++t) {
    for (int k = 0; k < 4; ++k) tetsOf[fill[mesh.tets[4 * t + k]]++] = t;
  }
  CsrMatrix a;
  a.rows = n;
  a.rowStart.assign(n + 1, 0);
  std::vector<std::int32_t> row;
  for (std::int32_t i = 0; i < n; ++i) {
    row.clear();
    row.push_back(i);
    for (std::int32_t k = tetStart[i]; k < tetStart[i + 1]; ++k) {
      for (int c = 0; c < 4; ++c) row.push_back(mesh.tets[4 * tetsOf[k] + c]);
    }
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    a.columns.insert(a.columns.end(), row.begin(), row.end());
    a.rowStart[i + 1] = static_cast<std::int32_t>(a.columns.size());
  }
  a.values.assign(a.columns.size(), 0.0);
  return a;
}

void addStiffness(const Mesh& mesh, const std::vector<double>& coefficientPerTet, CsrMatrix& a) {
  checkSize("the per-tet coefficient", coefficientPerTet.size(), mesh.tetCount());
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const TetGradients g = tetGradients(mesh, t);
    const double scale = coefficientPerTet[t] * g.volume;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        const auto& gi = g.gradient[i];
        const auto& gj = g.gradient[j];
        a.values[entry(a, mesh.tets[4 * t + i], mesh.tets[4 * t + j])] +=
            scale * (gi[0] * gj[0] + gi[1] * gj[1] + gi[2] * gj[2]);
      }
    }
  }
}

void addMass(const Mesh& mesh, double coefficient, CsrMatrix& a) {
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const double m = coefficient * tetGradients(mesh, t).volume / 20.0;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        a.values[entry(a, mesh.tets[4 * t + i], mesh.tets[4 * t + j])] += i == j ? 2.0 * m : m;
      }
    }
  }
}

void addLoad(const Mesh& mesh, const std::vector<double>& sourcePerTet, std::vector<double>& b) {
  checkSize("the per-tet source", sourcePerTet.size(), mesh.tetCount());
  checkSize("the load vector", b.size(), mesh.pointCount());
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const double share = sourcePerTet[t] * tetGradients(mesh, t).volume / 4.0;
    for (int k = 0; k < 4; ++k) b[mesh.tets[4 * t + k]] += share;
  }
}

void applyDirichlet(CsrMatrix& a, std::vector<double>& b, const std::vector<std::int32_t>& points,
                    const std::vector<double>& values) {
  checkSize("the Dirichlet values", values.size(), points.size());
  checkSize("the right-hand side", b.size(), a.rows);
  std::vector<char> fixed(a.rows, 0);
  std::vector<double> value(a.rows, 0.0);
  for (std::size_t k = 0; k < points.size(); ++k) {
    fixed[points[k]] = 1;
    value[points[k]] = values[k];
  }
  // Rebuilt in place: a row never grows, so the write position stays behind
  // the read position.
  std::int32_t out = 0;
  std::int32_t readStart = a.rowStart[0];
  for (std::int32_t i = 0; i < a.rows; ++i) {
    const std::int32_t readEnd = a.rowStart[i + 1];
    a.rowStart[i] = out;
    if (fixed[i]) {
      a.columns[out] = i;
      a.values[out] = 1.0;
      ++out;
      b[i] = value[i];
    } else {
      for (std::int32_t k = readStart; k < readEnd; ++k) {
        const std::int32_t j = a.columns[k];
        if (fixed[j]) {
          b[i] -= a.values[k] * value[j];
        } else {
          a.columns[out] = j;
          a.values[out] = a.values[k];
          ++out;
        }
      }
    }
    readStart = readEnd;
  }
  a.rowStart[a.rows] = out;
  a.columns.resize(out);
  a.values.resize(out);
}

std::vector<double> rowSums(const CsrMatrix& a) {
  std::vector<double> sums(a.rows, 0.0);
  for (std::int32_t i = 0; i < a.rows; ++i) {
    for (std::int32_t k = a.rowStart[i]; k < a.rowStart[i + 1]; ++k) sums[i] += a.values[k];
  }
  return sums;
}

std::vector<double> tetToPoints(const Mesh& mesh, const std::vector<double>& perTet) {
  checkSize("the per-tet field", perTet.size(), mesh.tetCount());
  std::vector<double> sum(mesh.pointCount(), 0.0);
  std::vector<double> weight(mesh.pointCount(), 0.0);
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const double v = tetGradients(mesh, t).volume;
    for (int k = 0; k < 4; ++k) {
      sum[mesh.tets[4 * t + k]] += v * perTet[t];
      weight[mesh.tets[4 * t + k]] += v;
    }
  }
  for (std::size_t i = 0; i < sum.size(); ++i) {
    if (weight[i] > 0.0) sum[i] /= weight[i];
  }
  return sum;
}

}  // namespace rfa
