// pbvr reference: a ray against one tetrahedron, in double precision.
//
// The tet is the intersection of its four face half-spaces; each face plane is
// oriented away from the opposite vertex, so either vertex order works. The ray
// is clipped against all four (and against [tMin, tMax], the near/far range);
// the scalar is the tet's linear interpolant, evaluated at the entry and exit.
#pragma once

#include <array>
#include <cmath>

#include "reference/ray_integrator.hpp"

namespace pbvr::detail {

using Point3 = std::array<double, 3>;

struct TetGeometry {
  std::array<Point3, 4> normal;  // outward (unnormalised) face normals
  std::array<double, 4> offset;  // inside: dot(normal, x) <= offset
  Point3 gradient;               // of the linear scalar
  Point3 origin;                 // vertex 0
  double scalarAtOrigin;         // scalar at vertex 0
};

inline double dot3(const Point3& a, const Point3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Point3 sub3(const Point3& a, const Point3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Point3 cross3(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// `v` and `s`: the four vertices and their scalars; the tet must not be
/// degenerate (the Scene gives degenerate cells volume 0; callers skip them).
inline TetGeometry makeTetGeometry(const std::array<Point3, 4>& v, const std::array<double, 4>& s) {
  TetGeometry g;
  for (int face = 0; face < 4; ++face) {
    const Point3& a = v[(face + 1) % 4];
    const Point3& b = v[(face + 2) % 4];
    const Point3& c = v[(face + 3) % 4];
    Point3 n = cross3(sub3(b, a), sub3(c, a));
    if (dot3(n, sub3(v[face], a)) > 0.0) n = {-n[0], -n[1], -n[2]};
    g.normal[face] = n;
    g.offset[face] = dot3(n, a);
  }
  // Gradient of the linear interpolant: solve [e1; e2; e3] grad = ds by Cramer's rule.
  const Point3 e1 = sub3(v[1], v[0]), e2 = sub3(v[2], v[0]), e3 = sub3(v[3], v[0]);
  const Point3 c23 = cross3(e2, e3), c31 = cross3(e3, e1), c12 = cross3(e1, e2);
  const double det = dot3(e1, c23);
  const double d1 = s[1] - s[0], d2 = s[2] - s[0], d3 = s[3] - s[0];
  for (int k = 0; k < 3; ++k) g.gradient[k] = (d1 * c23[k] + d2 * c31[k] + d3 * c12[k]) / det;
  g.origin = v[0];
  g.scalarAtOrigin = s[0];
  return g;
}

/// The part of the ray origin + t * direction, t in [tMin, tMax], inside the tet;
/// false when it is empty or a single point.
inline bool intersectTet(const TetGeometry& g, const Point3& origin, const Point3& direction,
                         double tMin, double tMax, RaySegment* out) {
  double enter = tMin, exit = tMax;
  for (int face = 0; face < 4; ++face) {
    const double towards = dot3(g.normal[face], direction);
    const double outside = dot3(g.normal[face], origin) - g.offset[face];  // > 0: outside
    if (towards < 0.0)
      enter = std::max(enter, -outside / towards);
    else if (towards > 0.0)
      exit = std::min(exit, -outside / towards);
    else if (outside > 0.0)
      return false;  // parallel to the face and outside it
    if (!(enter < exit)) return false;
  }
  const Point3 toOrigin = sub3(origin, g.origin);
  const double s0 = g.scalarAtOrigin + dot3(g.gradient, toOrigin);
  const double rate = dot3(g.gradient, direction);
  *out = {enter, exit, s0 + rate * enter, s0 + rate * exit};
  return true;
}

}  // namespace pbvr::detail
