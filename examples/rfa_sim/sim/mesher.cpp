#include "rfa/mesher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "rfa/assembly.hpp"

namespace rfa {

namespace {

// gmsh keeps one global model: one mesher at a time, and every call starts
// from and leaves a finalised gmsh, so repeated calls see no earlier state.
std::mutex gmshMutex;

class GmshSession {
 public:
  explicit GmshSession(const char* name) : lock_(gmshMutex) {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::model::add(name);
    // Sizes from the fields and the curvature only, not from the CAD points
    // or spread from the boundary, so that the tet count scales with them.
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  }
  ~GmshSession() { gmsh::finalize(); }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
};

// gmsh reports failures by exceptions of its own (or strings): one message.
[[noreturn]] void rethrowGmsh(const std::string& what) {
  std::string last;
  try {
    gmsh::logger::getLastError(last);
  } catch (...) {
  }
  throw std::runtime_error(what + (last.empty() ? std::string() : ": " + last));
}

template <typename F>
auto withGmsh(const std::string& what, F&& body) {
  try {
    return body();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    rethrowGmsh(what + ": " + e.what());
  } catch (...) {
    rethrowGmsh(what);
  }
}

std::size_t tetCount() {
  std::vector<std::size_t> tags, nodes;
  gmsh::model::mesh::getElementsByType(4, tags, nodes);
  return tags.size();
}

struct Box {
  double lo[3], hi[3];
  double centre(int d) const { return 0.5 * (lo[d] + hi[d]); }
  double extent(int d) const { return hi[d] - lo[d]; }
};

Box boundingBox(int dim, int tag) {
  Box b;
  gmsh::model::getBoundingBox(dim, tag, b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]);
  return b;
}

// The generated mesh as a Mesh: tets positively oriented, points numbered
// from 0 in gmsh's node order (only those the tets use), each surface class
// tagged on its nodes and on those of its boundary curves.
Mesh extractMesh(const std::vector<std::pair<std::vector<int>, std::uint8_t>>& surfaceTags) {
  std::vector<std::size_t> nodeTags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(nodeTags, coords, parametric, -1, -1, true, false);
  std::vector<std::size_t> tetTags, tetNodes;
  gmsh::model::mesh::getElementsByType(4, tetTags, tetNodes);
  if (tetTags.empty()) throw std::runtime_error("gmsh made no linear tets");

  std::unordered_map<std::size_t, std::size_t> coordOf;  // gmsh node tag -> its coords' slot
  coordOf.reserve(nodeTags.size());
  for (std::size_t i = 0; i < nodeTags.size(); ++i) coordOf.emplace(nodeTags[i], i);
  std::unordered_map<std::size_t, std::int32_t> index;  // gmsh node tag -> Mesh point
  index.reserve(nodeTags.size());
  Mesh mesh;
  mesh.tets.reserve(tetNodes.size());
  for (const std::size_t tag : tetNodes) {
    auto [it, added] = index.emplace(tag, static_cast<std::int32_t>(index.size()));
    if (added) {
      const auto slot = coordOf.find(tag);
      if (slot == coordOf.end()) throw std::runtime_error("a tet refers to an unknown node");
      for (int d = 0; d < 3; ++d) mesh.points.push_back(coords[3 * slot->second + d]);
    }
    mesh.tets.push_back(it->second);
  }
  for (std::int32_t t = 0; t < mesh.tetCount(); ++t) {
    if (tetGradients(mesh, t).signedVolume < 0.0) std::swap(mesh.tets[4 * t], mesh.tets[4 * t + 1]);
  }
  mesh.pointTags.assign(mesh.pointCount(), 0);
  for (const auto& [surfaces, bit] : surfaceTags) {
    for (const int surface : surfaces) {
      std::vector<std::size_t> tags;
      gmsh::model::mesh::getNodes(tags, coords, parametric, 2, surface, true, false);
      for (const std::size_t tag : tags) {
        const auto it = index.find(tag);
        if (it != index.end()) mesh.pointTags[it->second] |= bit;
      }
    }
  }
  return mesh;
}

// A Distance field to surfaces thresholded from sizeMin (within distMin) to
// sizeMax (beyond distMax); the fields made are appended to made.
int sizeNear(const std::vector<int>& surfaces, double sizeMin, double sizeMax, double distMin,
             double distMax, std::vector<int>& made) {
  namespace field = gmsh::model::mesh::field;
  const int distance = field::add("Distance");
  made.push_back(distance);
  field::setNumbers(distance, "FacesList", std::vector<double>(surfaces.begin(), surfaces.end()));
  field::setNumber(distance, "NumPointsPerCurve", 40);
  const int threshold = field::add("Threshold");
  made.push_back(threshold);
  field::setNumber(threshold, "IField", distance);
  field::setNumber(threshold, "LcMin", sizeMin);
  field::setNumber(threshold, "LcMax", sizeMax);
  field::setNumber(threshold, "DistMin", distMin);
  field::setNumber(threshold, "DistMax", distMax);
  return threshold;
}

void useMinimumOf(const std::vector<int>& sizes, std::vector<int>& made) {
  namespace field = gmsh::model::mesh::field;
  const int minimum = field::add("Min");
  made.push_back(minimum);
  field::setNumbers(minimum, "FieldsList", std::vector<double>(sizes.begin(), sizes.end()));
  field::setAsBackgroundMesh(minimum);
}

// The far size (over the block size) that makes about one tet, fitted to
// the default geometry's Delaunay counts: s = this * blockSize / cbrt(tets).
// HXT makes fewer tets from the same sizes (0.76 times as many, measured).
constexpr double kScaleForOneTet = 2.9;
constexpr double kHxtTetsPerDelaunayTet = 0.76;

void checkGeometry(const Geometry& g) {
  const double half = 0.5 * g.blockSize;
  const double apex = half - g.tipDepth;
  const double vesselZ = apex + 0.5 * g.tipLength;
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("rfa::meshLiverBlock: ") + what);
  };
  require(g.blockSize > 0 && g.needleRadius > 0 && g.vesselRadius > 0, "sizes must be > 0");
  require(g.tipDepth < g.blockSize - g.needleRadius, "the tip must end inside the block");
  require(g.tipLength > g.needleRadius && g.tipLength < g.tipDepth,
          "the exposed tip must be longer than the needle radius and shorter than its depth");
  require(std::abs(g.vesselOffset) - g.vesselRadius > 2 * g.needleRadius,
          "the vessel must clear the needle");
  require(
      std::abs(g.vesselOffset) + g.vesselRadius < half && std::abs(vesselZ) + g.vesselRadius < half,
      "the vessel must lie inside the block");
  require(g.targetTets >= 1000, "targetTets must be at least 1000");
}

}  // namespace

Mesh meshLiverBlock(const Geometry& g) {
  checkGeometry(g);
  const GmshSession session("rfa-liver");
  return withGmsh("rfa::meshLiverBlock: gmsh failed", [&] {
    namespace occ = gmsh::model::occ;
    // The block is centred on the origin; the needle's axis is the z axis,
    // its hemispherical end's apex tipDepth below the top face. The exposed
    // tip is the needle within tipLength of the apex; the vessel's axis is
    // at the middle of the exposed tip's height, vesselOffset away in y.
    const double half = 0.5 * g.blockSize;
    const double r = g.needleRadius;
    const double apex = half - g.tipDepth;
    const double tipTop = apex + g.tipLength;
    const double vesselZ = apex + 0.5 * g.tipLength;
    const double margin = 0.1 * g.blockSize;  // tools reach past the faces: clean cuts
    const int block = occ::addBox(-half, -half, -half, g.blockSize, g.blockSize, g.blockSize);
    const int shaft = occ::addCylinder(0, 0, tipTop, 0, 0, half + margin - tipTop, r);
    const int tip = occ::addCylinder(0, 0, apex + r, 0, 0, tipTop - apex - r, r);
    const int end = occ::addSphere(0, 0, apex + r, r);
    const int vessel = occ::addCylinder(-half - margin, g.vesselOffset, vesselZ,
                                        g.blockSize + 2 * margin, 0, 0, g.vesselRadius);
    gmsh::vectorpair tissue;
    std::vector<gmsh::vectorpair> map;
    occ::cut({{3, block}}, {{3, shaft}, {3, tip}, {3, end}, {3, vessel}}, tissue, map);
    occ::synchronize();
    if (tissue.size() != 1) throw std::runtime_error("the cut did not leave one volume");

    // Surfaces by where they lie: block faces are flat at +-half, needle
    // surfaces within its radius of the z axis (the tip's below tipTop),
    // the vessel wall around its axis.
    std::vector<int> electrode, shaftFaces, vesselWall, outer;
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    const double tol = 0.05 * r;
    for (const auto& [dim, tag] : surfaces) {
      const Box b = boundingBox(dim, tag);
      bool flat = false;
      for (int d = 0; d < 3; ++d) {
        flat = flat || (b.extent(d) < tol && std::abs(std::abs(b.centre(d)) - half) < tol);
      }
      const bool needle = std::abs(b.centre(0)) < tol && std::abs(b.centre(1)) < tol &&
                          b.extent(0) < 2 * r + 2 * tol && b.extent(1) < 2 * r + 2 * tol;
      const bool wall = std::abs(b.centre(1) - g.vesselOffset) < tol &&
                        std::abs(b.centre(2) - vesselZ) < tol &&
                        b.extent(1) < 2 * g.vesselRadius + 2 * tol;
      if (flat) {
        outer.push_back(tag);
      } else if (needle) {
        (b.centre(2) < tipTop ? electrode : shaftFaces).push_back(tag);
      } else if (wall) {
        vesselWall.push_back(tag);
      } else {
        throw std::runtime_error("surface " + std::to_string(tag) + " is none of the known ones");
      }
    }
    if (electrode.empty() || shaftFaces.empty() || vesselWall.empty() || outer.empty()) {
      throw std::runtime_error("the cut lost a boundary (electrode, shaft, vessel or block)");
    }

    // Sizes relative to a scale s (metres, the far size): fine at the tip,
    // where the Joule heat and the steep temperatures are, finer at the
    // vessel wall and the shaft than far away; the curvature rule keeps at
    // least 10 elements around the needle.
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 10);
    // The count goes as s^-3 where the fields rule, slower where the
    // curvature does: a first guess from a measured constant, then the
    // power law from the last mesh. A large target first meshes a pilot of
    // at most 60000 tets, so that a poor guess costs little.
    const double target = g.targetTets;
    const double pilot = std::min(target, 60000.0);
    // gmsh's Delaunay makes fewer slivers (55k tets: 41 with 6 sqrt(2) V /
    // l_max^3 < 0.1, against 620 for HXT), HXT is faster (1M tets in 8 s,
    // against about 40 s): Delaunay up to a few 100k tets, HXT above.
    const auto algorithmFor = [](double tets) { return tets <= 300000.0 ? 1 : 10; };
    std::vector<int> fields;
    const auto meshAt = [&](double s, double expected) {
      gmsh::model::mesh::clear();
      gmsh::option::setNumber("Mesh.Algorithm3D", algorithmFor(expected));
      for (const int f : fields) gmsh::model::mesh::field::remove(f);
      fields.clear();
      useMinimumOf({sizeNear(electrode, 0.1 * s, s, 0.1 * g.tipLength, 1.25 * g.tipLength, fields),
                    sizeNear(shaftFaces, 0.2 * s, s, 0.0, 0.5 * g.tipLength, fields),
                    sizeNear(vesselWall, 0.25 * s, s, 0.0, 3.0 * g.vesselRadius, fields)},
                   fields);
      gmsh::option::setNumber("Mesh.MeshSizeMax", s);
      gmsh::model::mesh::generate(3);
      return static_cast<double>(tetCount());
    };
    const auto close = [&](double count) { return std::abs(count / target - 1.0) < 0.1; };
    double s = kScaleForOneTet * g.blockSize / std::cbrt(pilot);
    double count = meshAt(s, pilot);
    bool done = pilot == target && close(count);
    double exponent = 3.0;  // count ~ s^-exponent, measured after two meshes
    for (int attempt = 0; attempt < 3 && !done; ++attempt) {
      double next = s * std::pow(count / target, 1.0 / exponent);
      if (attempt == 0 && algorithmFor(target) != algorithmFor(pilot)) {
        next *= std::cbrt(kHxtTetsPerDelaunayTet);
      }
      const double nextCount = meshAt(next, target);
      const bool sameAlgorithm =
          algorithmFor(target) == algorithmFor(attempt == 0 ? pilot : target);
      if (sameAlgorithm && nextCount != count && next != s) {
        exponent = std::clamp(-std::log(nextCount / count) / std::log(next / s), 1.5, 3.5);
      }
      s = next;
      count = nextCount;
      done = close(count);
    }
    return extractMesh(
        {{electrode, kElectrode}, {shaftFaces, kShaft}, {vesselWall, kVessel}, {outer, kOuter}});
  });
}

Mesh meshBox(double lx, double ly, double lz, double h) {
  if (!(lx > 0 && ly > 0 && lz > 0 && h > 0)) {
    throw std::invalid_argument("rfa::meshBox: the lengths and the element size must be > 0");
  }
  const GmshSession session("rfa-box");
  return withGmsh("rfa::meshBox: gmsh failed", [&] {
    gmsh::model::occ::addBox(0, 0, 0, lx, ly, lz);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMin", h);
    gmsh::option::setNumber("Mesh.MeshSizeMax", h);
    gmsh::model::mesh::generate(3);
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    std::vector<int> faces;
    for (const auto& dimTag : surfaces) faces.push_back(dimTag.second);
    return extractMesh({{faces, kOuter}});
  });
}

Mesh meshSphericalShell(double r0, double r1, double h, double growth) {
  if (!(r0 > 0 && r1 > r0 && h > 0 && growth >= 1.0)) {
    throw std::invalid_argument(
        "rfa::meshSphericalShell: needs 0 < r0 < r1, h > 0 and growth >= 1");
  }
  const GmshSession session("rfa-shell");
  return withGmsh("rfa::meshSphericalShell: gmsh failed", [&] {
    namespace occ = gmsh::model::occ;
    gmsh::vectorpair shell;
    std::vector<gmsh::vectorpair> map;
    occ::cut({{3, occ::addSphere(0, 0, 0, r1)}}, {{3, occ::addSphere(0, 0, 0, r0)}}, shell, map);
    occ::synchronize();
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    std::vector<int> inner, outer;
    for (const auto& [dim, tag] : surfaces) {
      // The two spheres differ in size: the bounding box tells them apart.
      (boundingBox(dim, tag).extent(0) < r0 + r1 ? inner : outer).push_back(tag);
    }
    if (inner.empty() || outer.empty()) throw std::runtime_error("the cut lost a sphere");
    std::vector<int> fields;
    useMinimumOf({sizeNear(inner, h, growth * h, 0.0, r1 - r0, fields)}, fields);
    gmsh::option::setNumber("Mesh.MeshSizeMax", growth * h);
    gmsh::model::mesh::generate(3);
    return extractMesh({{inner, kElectrode}, {outer, kOuter}});
  });
}

}  // namespace rfa
