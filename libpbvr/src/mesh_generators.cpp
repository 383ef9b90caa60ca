// pbvr: the graded box mesh.
//
// Layout: grid line i along an axis sits at -size/2 + size * expm1(i L) / expm1(n L), with
// L = ln(r). The spacing of cube i is then proportional to r^i, so it grows geometrically
// from the (-,-,-) corner to the (+,+,+) corner, and every cube of the Kuhn split below has
// volume h_x h_y h_z / 6. Largest over smallest tet volume is r^(3 (n-1)); choosing
// r = 10^(decades / (3 (n-1))) makes it exactly 10^decades. expm1 keeps the spacing exact
// when r is close to 1 (where r^i - 1 would cancel).
//
// Orientation: every tet has positive signed volume, det[p1-p0, p2-p0, p3-p0] > 0 (the
// convention of validateMesh and VTK: p0 p1 p2 counter-clockwise seen from p3).
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "allocation_failure.hpp"
#include "pbvr/error.hpp"
#include "pbvr/mesh_generators.hpp"

namespace pbvr {

namespace {

// The cap keeps every tet resolvable: at 12 decades a cube is at most 10^4 times longer
// along one axis than along another, so its tets stay far above validateMesh's
// degenerate-volume threshold, and the smallest spacing (1e-4 of the box for n = 2, ~1e-5
// for n = 100) is still many ulps wide in the float coordinates a Scene keeps.
constexpr double kMaxVolumeDecades = 12.0;
constexpr int kMaxCubesPerAxis = 1000;

void validateOptions(const GradedBoxOptions& options) {
  if (options.cubesPerAxis < 1 || options.cubesPerAxis > kMaxCubesPerAxis)
    throw InvalidArgumentError("makeGradedBoxMesh: cubesPerAxis must be in 1.." +
                               std::to_string(kMaxCubesPerAxis) + ", got " +
                               std::to_string(options.cubesPerAxis));
  if (!(options.volumeDecades >= 0.0 && options.volumeDecades <= kMaxVolumeDecades))
    throw InvalidArgumentError("makeGradedBoxMesh: volumeDecades must be in [0, " +
                               std::to_string(kMaxVolumeDecades) + "], got " +
                               std::to_string(options.volumeDecades));
  if (!(std::isfinite(options.size) && options.size > 0.0))
    throw InvalidArgumentError("makeGradedBoxMesh: size must be finite and positive, got " +
                               std::to_string(options.size));
}

// The n + 1 grid line positions along one axis; the end points are exactly +-size/2.
std::vector<double> gridLines(int n, double volumeDecades, double size) {
  std::vector<double> lines(static_cast<std::size_t>(n) + 1);
  const double half = 0.5 * size;
  // One cube has nothing to grade against: its single volume is both the largest and
  // the smallest, so the ratio is 1 whatever volumeDecades asks for.
  const double logRatio =
      n > 1 ? volumeDecades * std::log(10.0) / (3.0 * static_cast<double>(n - 1)) : 0.0;
  const double total = logRatio > 0.0 ? std::expm1(n * logRatio) : 0.0;
  for (int i = 0; i <= n; ++i) {
    const double fraction =
        logRatio > 0.0 ? std::expm1(i * logRatio) / total : static_cast<double>(i) / n;
    lines[static_cast<std::size_t>(i)] = -half + size * fraction;
  }
  lines.front() = -half;
  lines.back() = half;
  return lines;
}

// The 6 tets around the diagonal v0-v6 of a cube, in the usual hex numbering
// (v0..v3 the bottom face counter-clockwise, v4..v7 above them). Each tet follows one
// monotone edge path v0 -> v6; tets of odd axis permutations list their middle vertices
// swapped so that all six are positive. Neighbouring cubes split their shared face along
// the same diagonal, so the mesh conforms.
constexpr std::array<std::array<int, 4>, 6> kCubeTets{{
    {0, 1, 2, 6},  // x y z
    {0, 5, 1, 6},  // x z y
    {0, 2, 3, 6},  // y x z
    {0, 3, 7, 6},  // y z x
    {0, 4, 5, 6},  // z x y
    {0, 7, 4, 6},  // z y x
}};

// Offsets of hex vertex v0..v7 in grid steps (dx, dy, dz).
constexpr std::array<std::array<int, 3>, 8> kHexCorners{{
    {0, 0, 0},
    {1, 0, 0},
    {1, 1, 0},
    {0, 1, 0},
    {0, 0, 1},
    {1, 0, 1},
    {1, 1, 1},
    {0, 1, 1},
}};

TetMesh gradedBoxMesh(const GradedBoxOptions& options) {
  const int n = options.cubesPerAxis;
  const std::int64_t side = n + 1;
  const std::vector<double> lines = gridLines(n, options.volumeDecades, options.size);

  TetMesh mesh;
  const std::int64_t pointCount = side * side * side;
  mesh.xyz.resize(static_cast<std::size_t>(3 * pointCount));
  TetMesh::Field radial{"radial", std::vector<double>(static_cast<std::size_t>(pointCount))};
  TetMesh::Field wave{"wave", std::vector<double>(static_cast<std::size_t>(pointCount))};
  const double half = 0.5 * options.size;
  std::int64_t point = 0;
  for (std::int64_t k = 0; k < side; ++k)
    for (std::int64_t j = 0; j < side; ++j)
      for (std::int64_t i = 0; i < side; ++i, ++point) {
        const double x = lines[static_cast<std::size_t>(i)];
        const double y = lines[static_cast<std::size_t>(j)];
        const double z = lines[static_cast<std::size_t>(k)];
        const auto p = static_cast<std::size_t>(point);
        mesh.xyz[3 * p + 0] = x;
        mesh.xyz[3 * p + 1] = y;
        mesh.xyz[3 * p + 2] = z;
        // Both fields see the box scaled to [-1, 1]^3, so they do not depend on size.
        const double u = x / half, v = y / half, w = z / half;
        radial.values[p] = std::sqrt(u * u + v * v + w * w);
        wave.values[p] = 0.5 + 0.5 * std::sin(3.0 * u) * std::cos(3.0 * v) * std::sin(3.0 * w);
      }

  std::array<std::int64_t, 8> cornerOffset{};
  for (std::size_t c = 0; c < kHexCorners.size(); ++c)
    cornerOffset[c] = kHexCorners[c][0] + side * (kHexCorners[c][1] + side * kHexCorners[c][2]);

  const std::int64_t cubeCount = static_cast<std::int64_t>(n) * n * n;
  mesh.tets.resize(static_cast<std::size_t>(cubeCount * 6 * 4));
  std::int64_t* out = mesh.tets.data();
  for (std::int64_t k = 0; k < n; ++k)
    for (std::int64_t j = 0; j < n; ++j)
      for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t base = i + side * (j + side * k);
        for (const auto& tet : kCubeTets)
          for (const int corner : tet)
            *out++ = base + cornerOffset[static_cast<std::size_t>(corner)];
      }

  mesh.fields.push_back(std::move(radial));
  mesh.fields.push_back(std::move(wave));
  return mesh;
}

}  // namespace

TetMesh makeGradedBoxMesh(const GradedBoxOptions& options) {
  validateOptions(options);
  const std::int64_t cubes =
      static_cast<std::int64_t>(options.cubesPerAxis) * options.cubesPerAxis * options.cubesPerAxis;
  return detail::convertAllocationFailure(
      "the graded box mesh of " + std::to_string(6 * cubes) + " tetrahedra",
      [&] { return gradedBoxMesh(options); });
}

}  // namespace pbvr
