#include "rfa/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pbvr/io.hpp"

namespace rfa {

namespace {

constexpr const char* kTagField = "boundary";
constexpr int kAllTags = kElectrode | kShaft | kVessel | kOuter;

}  // namespace

void writeMesh(const std::string& path, const Mesh& mesh) {
  pbvr::TetMesh out;
  out.xyz = mesh.points;
  out.tets.assign(mesh.tets.begin(), mesh.tets.end());
  pbvr::TetMesh::Field tags{kTagField, {}};
  tags.values.assign(mesh.pointTags.begin(), mesh.pointTags.end());
  out.fields.push_back(std::move(tags));
  pbvr::writePbvrMesh(path, out);
}

Mesh readMesh(const std::string& path) {
  const pbvr::TetMesh in = pbvr::readPbvrMesh(path);
  const auto fail = [&](const std::string& what) {
    return std::runtime_error("rfa::readMesh: " + path + ": " + what);
  };
  const auto field = std::find_if(in.fields.begin(), in.fields.end(),
                                  [](const auto& f) { return f.name == kTagField; });
  if (field == in.fields.end()) throw fail("no \"boundary\" field (not an RFA mesh?)");
  Mesh mesh;
  mesh.points = in.xyz;
  mesh.tets.reserve(in.tets.size());
  for (const std::int64_t v : in.tets) {
    // The pbvm reader has checked the indices against the point count; the
    // int32 range is what this model (and cuSPARSE's 32-bit indices) takes.
    if (v > INT32_MAX) throw fail("a vertex index beyond the 32-bit range");
    mesh.tets.push_back(static_cast<std::int32_t>(v));
  }
  mesh.pointTags.reserve(field->values.size());
  for (std::size_t i = 0; i < field->values.size(); ++i) {
    const double tag = field->values[i];
    if (!(tag >= 0.0 && tag <= kAllTags && tag == std::floor(tag))) {
      throw fail("point " + std::to_string(i) + " has boundary tag " + std::to_string(tag) +
                 ", not a set of PointTag bits");
    }
    mesh.pointTags.push_back(static_cast<std::uint8_t>(tag));
  }
  return mesh;
}

}  // namespace rfa
