// The RFA model's mesh: P1 tets in metres, with what each point touches.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rfa {

/// Bits of Mesh::pointTags: which boundary a point lies on (a point may lie on several).
enum PointTag : std::uint8_t {
  kElectrode = 1,  // the needle's exposed tip: phi = voltage
  kShaft = 2,      // the insulated shaft: no current, no heat flux (natural condition)
  kVessel = 4,     // the blood vessel's wall: T = blood temperature (a heat sink)
  kOuter = 8,      // the tissue block's outer boundary: phi = 0, T = body temperature
};

struct Mesh {
  std::vector<double> points;           // 3 per point, x y z interleaved, metres
  std::vector<std::int32_t> tets;       // 4 per tet, zero-based
  std::vector<std::uint8_t> pointTags;  // one per point, PointTag bits

  std::int32_t pointCount() const { return static_cast<std::int32_t>(points.size() / 3); }
  std::int32_t tetCount() const { return static_cast<std::int32_t>(tets.size() / 4); }
};

/// Writes the mesh as a .pbvm file (pbvr::writePbvrMesh) with the tags as a
/// field named "boundary", so that it travels to a machine without gmsh.
void writeMesh(const std::string& path, const Mesh& mesh);
/// Reads what writeMesh wrote. Throws std::runtime_error naming the file
/// and the problem (no "boundary" field, a tag that is not a PointTag set).
Mesh readMesh(const std::string& path);

}  // namespace rfa
