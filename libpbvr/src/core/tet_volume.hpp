// pbvr: a tet's volume and whether it is degenerate, in double: written once
// for the host's mesh analysis (mesh.cpp) and the device's (cuda/device_scene.cu),
// so both call the same cells degenerate and give them the same volumes.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "pbvr/mesh.hpp"

namespace pbvr::detail {

struct TetVolume {
  double signedVolume;  // positive for the positive orientation
  bool degenerate;      // repeated vertices or |V| <= kDegenerateRelativeVolume * L^3
};

/// Corners p[k] = (x, y, z) of vertices v[k].
PBVR_HD inline TetVolume tetVolume(const double p[4][3], const std::int64_t v[4]) {
  double e[3][3];
  double longestEdge2 = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) e[i][k] = p[i + 1][k] - p[0][k];
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) d2 += (p[j][k] - p[i][k]) * (p[j][k] - p[i][k]);
      longestEdge2 = longestEdge2 > d2 ? longestEdge2 : d2;
    }
  const double signedVolume = (e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                               e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                               e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
                              6.0;
  const bool repeated =
      v[0] == v[1] || v[0] == v[2] || v[0] == v[3] || v[1] == v[2] || v[1] == v[3] || v[2] == v[3];
  const double longestEdge = sqrt(longestEdge2);
  const double magnitude = signedVolume < 0.0 ? -signedVolume : signedVolume;
  return {signedVolume, repeated || magnitude <= kDegenerateRelativeVolume * longestEdge *
                                                     longestEdge * longestEdge};
}

}  // namespace pbvr::detail
