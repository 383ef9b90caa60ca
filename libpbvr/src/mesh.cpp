#include "pbvr/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/tet_volume.hpp"
#include "mesh_analysis.hpp"
#include "pbvr/error.hpp"

namespace pbvr {

std::int64_t valueTypeSize(ValueType type) {
  switch (type) {
    case ValueType::Float32:
    case ValueType::Int32:
      return 4;
    case ValueType::Float64:
    case ValueType::Int64:
      return 8;
  }
  return 0;
}

namespace {
// memcpy, not a cast: a byte stride need not keep the elements aligned.
template <typename T>
T load(const unsigned char* address) {
  T value;
  std::memcpy(&value, address, sizeof value);
  return value;
}
}  // namespace

double ArrayView::at(std::int64_t index) const {
  const std::int64_t stride = strideBytes != 0 ? strideBytes : valueTypeSize(type);
  const auto* address = static_cast<const unsigned char*>(data) + index * stride;
  switch (type) {
    case ValueType::Float32:
      return load<float>(address);
    case ValueType::Float64:
      return load<double>(address);
    case ValueType::Int32:
      return load<std::int32_t>(address);
    case ValueType::Int64:
      return static_cast<double>(load<std::int64_t>(address));
  }
  return 0.0;
}

namespace {
template <typename T>
PointsView interleavedPoints(const T* xyz, std::int64_t n) {
  const std::int64_t stride = 3 * sizeof(T);
  // An empty mesh's storage may be null: no offset from it (undefined
  // behaviour, found by fuzzing the AVS UCD reader).
  const T* y = xyz == nullptr ? nullptr : xyz + 1;
  const T* z = xyz == nullptr ? nullptr : xyz + 2;
  return {ArrayView::of(xyz, n, stride), ArrayView::of(y, n, stride), ArrayView::of(z, n, stride)};
}
}  // namespace

PointsView PointsView::interleaved(const float* xyz, std::int64_t n) {
  return interleavedPoints(xyz, n);
}
PointsView PointsView::interleaved(const double* xyz, std::int64_t n) {
  return interleavedPoints(xyz, n);
}
PointsView PointsView::separate(const float* x, const float* y, const float* z, std::int64_t n) {
  return {ArrayView::of(x, n), ArrayView::of(y, n), ArrayView::of(z, n)};
}
PointsView PointsView::separate(const double* x, const double* y, const double* z, std::int64_t n) {
  return {ArrayView::of(x, n), ArrayView::of(y, n), ArrayView::of(z, n)};
}

std::int64_t TetsView::index(std::int64_t cell, int corner) const {
  if (type == ValueType::Int64) return static_cast<const std::int64_t*>(data)[4 * cell + corner];
  return static_cast<const std::int32_t*>(data)[4 * cell + corner];
}

const FieldView* TetMeshView::findField(std::string_view name) const {
  for (const FieldView& field : fields)
    if (field.name == name) return &field;
  return nullptr;
}

TetMeshView TetMesh::view() const {
  TetMeshView v;
  v.points = PointsView::interleaved(xyz.data(), pointCount());
  v.tets = TetsView::of(tets.data(), cellCount());
  for (const Field& field : fields)
    v.fields.push_back({field.name, ArrayView::of(field.values.data(),
                                                  static_cast<std::int64_t>(field.values.size()))});
  return v;
}

MeshCheck validateMesh(const TetMeshView& mesh, std::string_view fieldName) {
  return detail::analyzeMesh(mesh, fieldName, nullptr);
}

namespace detail {
namespace {

std::string pointName(std::int64_t point) {
  return "point " + std::to_string(point);
}

// The Scene renders in float: a finite double beyond FLT_MAX would become inf.
bool fitsFloat(double value) {
  return std::isfinite(value) && std::abs(value) <= std::numeric_limits<float>::max();
}

}  // namespace

void checkArray(const ArrayView& array, const std::string& what, std::int64_t expectedCount) {
  if (array.type != ValueType::Float32 && array.type != ValueType::Float64)
    throw InvalidMeshError(what + ": values must be float or double");
  if (array.count != expectedCount)
    throw InvalidMeshError(what + " has " + std::to_string(array.count) + " values, expected " +
                           std::to_string(expectedCount));
  if (array.count > 0 && array.data == nullptr) throw InvalidMeshError(what + ": null pointer");
  if (array.strideBytes < 0) throw InvalidMeshError(what + ": negative stride");
}

void checkField(const FieldView& field, std::int64_t points) {
  checkArray(field.values, "field '" + field.name + "'", points);
  for (std::int64_t p = 0; p < points; ++p)
    if (!fitsFloat(field.values.at(p)))
      throw InvalidMeshError("field '" + field.name + "' is not finite in float at " +
                             pointName(p) + " (" + std::to_string(field.values.at(p)) + ")");
}

MeshCheck analyzeMesh(const TetMeshView& mesh, std::string_view fieldName,
                      std::vector<double>* volumes) {
  const std::int64_t points = mesh.points.count();
  const std::int64_t cells = mesh.tets.cellCount;
  if (points <= 0) throw InvalidMeshError("the mesh has no points");
  if (cells <= 0) throw InvalidMeshError("the mesh has no cells");
  checkArray(mesh.points.x, "x coordinates", points);
  checkArray(mesh.points.y, "y coordinates", points);
  checkArray(mesh.points.z, "z coordinates", points);
  if (mesh.tets.type != ValueType::Int32 && mesh.tets.type != ValueType::Int64)
    throw InvalidMeshError("tet indices must be int32 or int64");
  if (mesh.tets.data == nullptr) throw InvalidMeshError("tet indices: null pointer");

  for (std::int64_t p = 0; p < points; ++p) {
    const double x = mesh.points.x.at(p), y = mesh.points.y.at(p), z = mesh.points.z.at(p);
    if (!fitsFloat(x) || !fitsFloat(y) || !fitsFloat(z))
      throw InvalidMeshError(pointName(p) + " has a coordinate that is not finite in float (" +
                             std::to_string(x) + ", " + std::to_string(y) + ", " +
                             std::to_string(z) + ")");
  }

  if (!fieldName.empty()) {
    const FieldView* field = mesh.findField(fieldName);
    if (field == nullptr) {
      std::string names;
      for (const FieldView& f : mesh.fields) names += (names.empty() ? "" : ", ") + f.name;
      throw InvalidMeshError("no field '" + std::string(fieldName) +
                             "' in the mesh (fields: " + (names.empty() ? "none" : names) + ")");
    }
    checkField(*field, points);
  }

  MeshCheck check;
  check.cells = cells;
  if (volumes != nullptr) volumes->assign(static_cast<std::size_t>(cells), 0.0);
  for (std::int64_t c = 0; c < cells; ++c) {
    std::int64_t v[4];
    for (int corner = 0; corner < 4; ++corner) {
      v[corner] = mesh.tets.index(c, corner);
      if (v[corner] < 0 || v[corner] >= points)
        throw InvalidMeshError("tet " + std::to_string(c) + " refers to point " +
                               std::to_string(v[corner]) + ", but the mesh has " +
                               std::to_string(points) + " points");
    }
    double p[4][3];
    for (int corner = 0; corner < 4; ++corner) {
      p[corner][0] = mesh.points.x.at(v[corner]);
      p[corner][1] = mesh.points.y.at(v[corner]);
      p[corner][2] = mesh.points.z.at(v[corner]);
    }
    const TetVolume tet = tetVolume(p, v);
    if (tet.degenerate) {
      ++check.degenerateCells;
      continue;
    }
    const double signedVolume = tet.signedVolume;
    if (signedVolume < 0.0) ++check.negativeCells;
    if (volumes != nullptr) (*volumes)[static_cast<std::size_t>(c)] = std::abs(signedVolume);
  }
  return check;
}

Vec3 floatOrigin(const Bounds& bounds) {
  constexpr double kFarFromTheOrigin = 16.0;  // radii
  const Vec3 centre = bounds.center();
  const double far = std::max({std::abs(centre[0]), std::abs(centre[1]), std::abs(centre[2])});
  if (far > kFarFromTheOrigin * std::max(bounds.radius(), 1e-300)) return centre;
  return {0.0, 0.0, 0.0};
}

}  // namespace detail
}  // namespace pbvr
