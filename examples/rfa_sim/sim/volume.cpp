#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rfa/assembly.hpp"
#include "rfa/model.hpp"

namespace rfa {

namespace {

double det3(const double a[3], const double b[3], const double c[3]) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// |det(b - a, c - a, d - a)|: six times the volume of a tet in the reference
// frame, i.e. its fraction of the reference tet.
double refFraction(const double a[3], const double b[3], const double c[3], const double d[3]) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  return std::abs(det3(u, v, w));
}

}  // namespace

double fractionAbove(const double f[4], double threshold) {
  double s[4] = {f[0], f[1], f[2], f[3]};
  std::sort(s, s + 4);
  const double t = threshold;
  if (t >= s[3]) return 0.0;
  if (t <= s[0]) return 1.0;
  // The fraction is invariant under relabelling the vertices, so work in
  // the reference tet whose vertex k carries the k-th smallest value. Each
  // case uses the edge parameters (t - f_i) / (f_j - f_i) of edges the level
  // set crosses, which lie in [0, 1] with positive denominators: no
  // cancellation, whatever the ties.
  if (t < s[1]) {  // below: the corner tet at vertex 0
    return 1.0 -
           (t - s[0]) / (s[1] - s[0]) * (t - s[0]) / (s[2] - s[0]) * (t - s[0]) / (s[3] - s[0]);
  }
  if (t >= s[2]) {  // above: the corner tet at vertex 3
    return (s[3] - t) / (s[3] - s[0]) * (s[3] - t) / (s[3] - s[1]) * (s[3] - t) / (s[3] - s[2]);
  }
  // Vertices 0 and 1 below, 2 and 3 above: the part below is a prism with
  // triangles (v0, p02, p03) and (v1, p12, p13), p_ij the crossing on edge ij;
  // its quads lie in two faces of the tet and in the level plane.
  const double vertex[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const auto crossing = [&](int i, int j, double* p) {
    const double a = (t - s[i]) / (s[j] - s[i]);
    for (int k = 0; k < 3; ++k) p[k] = (1.0 - a) * vertex[i][k] + a * vertex[j][k];
  };
  double p02[3], p03[3], p12[3], p13[3];
  crossing(0, 2, p02);
  crossing(0, 3, p03);
  crossing(1, 2, p12);
  crossing(1, 3, p13);
  const double* v0 = vertex[0];
  const double* v1 = vertex[1];
  const double below = refFraction(v0, p02, p03, v1) + refFraction(p02, p03, v1, p12) +
                       refFraction(p03, v1, p12, p13);
  return 1.0 - below;
}

std::vector<double> tetVolumes(const Mesh& mesh) {
  std::vector<double> v(mesh.tetCount());
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) v[t] = tetGradients(mesh, t).volume;
  return v;
}

double volumeAbove(const Mesh& mesh, const std::vector<double>& field, double threshold) {
  if (field.size() != static_cast<std::size_t>(mesh.pointCount())) {
    throw std::invalid_argument("rfa::volumeAbove: the field's size is not the point count");
  }
  double volume = 0.0;
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    const double f[4] = {field[mesh.tets[4 * t]], field[mesh.tets[4 * t + 1]],
                         field[mesh.tets[4 * t + 2]], field[mesh.tets[4 * t + 3]]};
    const double fraction = fractionAbove(f, threshold);
    if (fraction > 0.0) volume += fraction * tetGradients(mesh, t).volume;
  }
  return volume;
}

}  // namespace rfa
