#include "pbvr/scene.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "allocation_failure.hpp"
#include "mesh_analysis.hpp"
#include "pbvr/error.hpp"

namespace pbvr {
namespace {

std::atomic<std::uint64_t> nextSceneId{1};

// Float32, packed and aligned: what the backends read.
bool readableInPlace(const ArrayView& array) {
  return array.type == ValueType::Float32 &&
         (array.strideBytes == 0 || array.strideBytes == sizeof(float)) &&
         reinterpret_cast<std::uintptr_t>(array.data) % alignof(float) == 0;
}

// `array` - shift as float: in place (Borrow, readable, no shift) or
// converted into `own`. Returns the bytes written.
std::int64_t floats(const ArrayView& array, SceneArrays arrays, double shift,
                    std::span<const float>& values, std::vector<float>& own) {
  const auto count = static_cast<std::size_t>(array.count);
  if (arrays == SceneArrays::Borrow && readableInPlace(array) && shift == 0.0) {
    values = {static_cast<const float*>(array.data), count};
    return 0;
  }
  own.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    own[i] = static_cast<float>(array.at(static_cast<std::int64_t>(i)) - shift);
  values = own;
  return static_cast<std::int64_t>(count * sizeof(float));
}

bool contains(const Bounds& outer, const Bounds& inner) {
  for (int k = 0; k < 3; ++k)
    if (!(outer.min[k] <= inner.min[k] && inner.max[k] <= outer.max[k])) return false;
  return true;
}

}  // namespace

Scene::Scene(const TetMeshView& mesh, std::string_view fieldName, SceneArrays arrays) {
  if (fieldName.empty()) {
    if (mesh.fields.empty()) throw InvalidMeshError("the mesh has no fields to render");
    fieldName = mesh.fields.front().name;
  }
  takeMesh(mesh, fieldName, arrays);
  takeField(*mesh.findField(fieldName), arrays);
}

Scene::Scene(const TetMeshView& mesh, std::string_view fieldName, const Subdomain& subdomain,
             SceneArrays arrays) {
  if (fieldName.empty()) {
    if (mesh.fields.empty()) throw InvalidMeshError("the mesh has no fields to render");
    fieldName = mesh.fields.front().name;
  }
  takeMesh(mesh, fieldName, arrays, &subdomain);
  takeField(*mesh.findField(fieldName), arrays);
}

Scene::Scene(const PointsView& points, const TetsView& tets, SceneArrays arrays) {
  takeMesh(TetMeshView{points, tets, {}}, {}, arrays);
  field_ = std::make_shared<Field>();
  id_ = nextSceneId.fetch_add(1);
}

void Scene::takeMesh(const TetMeshView& mesh, std::string_view fieldName, SceneArrays arrays,
                     const Subdomain* subdomain) {
  const std::int64_t points = mesh.points.count();
  if (points > std::numeric_limits<std::int32_t>::max() ||
      mesh.tets.cellCount > std::numeric_limits<std::int32_t>::max())
    throw InvalidArgumentError(
        "meshes with more than 2^31 - 1 points or cells are not supported (the kernels index "
        "points with int32)");
  // About 4 floats per point, 4 indices and a volume per cell, and the
  // analysis's scratch: the size the message quotes.
  const std::int64_t bytes = points * 16 + mesh.tets.cellCount * 24;
  auto built = std::make_shared<Mesh>();
  detail::convertAllocationFailure(
      "the scene's copy of the mesh (" + std::to_string(points) + " points, " +
          std::to_string(mesh.tets.cellCount) + " cells, about " + std::to_string(bytes >> 20) +
          " MiB)",
      [&] {
        built->check = detail::analyzeMesh(mesh, fieldName, &built->cellVolume);
        built->pointCount = points;
        built->cellCount = mesh.tets.cellCount;
        double lo[3] = {std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity()};
        double hi[3] = {-lo[0], -lo[1], -lo[2]};
        for (std::int64_t p = 0; p < points; ++p) {
          const double c[3] = {mesh.points.x.at(p), mesh.points.y.at(p), mesh.points.z.at(p)};
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], c[k]);
            hi[k] = std::max(hi[k], c[k]);
          }
        }
        built->bounds = {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
        built->domainBounds = built->bounds;
        if (subdomain != nullptr) takeSubdomain(*subdomain, mesh.tets.cellCount, *built);
        // A mesh far from the origin is stored relative to its centre, in
        // double, and the renderers move the camera by the same amount.
        // From the whole mesh's bounds: a subdomain gets the whole mesh's
        // origin, so its float points are the whole mesh's, bit for bit.
        built->origin = detail::floatOrigin(built->domainBounds);
        bytesConverted_ += floats(mesh.points.x, arrays, built->origin[0], built->px, built->ownX);
        bytesConverted_ += floats(mesh.points.y, arrays, built->origin[1], built->py, built->ownY);
        bytesConverted_ += floats(mesh.points.z, arrays, built->origin[2], built->pz, built->ownZ);

        const std::int64_t cells = mesh.tets.cellCount;
        if (arrays == SceneArrays::Borrow && mesh.tets.type == ValueType::Int32) {
          built->tets = {static_cast<const std::int32_t*>(mesh.tets.data),
                         static_cast<std::size_t>(4 * cells)};
        } else {
          built->ownTets.resize(static_cast<std::size_t>(4 * cells));
          for (std::int64_t c = 0; c < cells; ++c)
            for (int corner = 0; corner < 4; ++corner)
              built->ownTets[static_cast<std::size_t>(4 * c + corner)] =
                  static_cast<std::int32_t>(mesh.tets.index(c, corner));
          built->tets = built->ownTets;
          bytesConverted_ += 16 * cells;
        }
        for (double v : built->cellVolume) built->volumeSum.add(v);
        built->totalVolume = built->volumeSum.value();
      });
  if (subdomain == nullptr && !(built->totalVolume > 0.0))
    throw InvalidMeshError("every cell of the mesh is degenerate");
  built->id = nextSceneId.fetch_add(1);
  mesh_ = std::move(built);
}

void Scene::takeSubdomain(const Subdomain& subdomain, std::int64_t cells, Mesh& built) {
  if (!subdomain.cellIds.empty() && static_cast<std::int64_t>(subdomain.cellIds.size()) != cells)
    throw InvalidArgumentError("the subdomain gives " + std::to_string(subdomain.cellIds.size()) +
                               " global cell ids for " + std::to_string(cells) + " cells");
  if (subdomain.firstCellId < 0)
    throw InvalidArgumentError("the subdomain's first cell id is negative");
  for (std::size_t c = 0; c < subdomain.cellIds.size(); ++c)
    if (subdomain.cellIds[c] < 0)
      throw InvalidArgumentError("global cell id of cell " + std::to_string(c) + " is negative (" +
                                 std::to_string(subdomain.cellIds[c]) + ")");
  if (cells > 0 && !contains(subdomain.bounds, built.bounds))
    throw InvalidArgumentError(
        "the subdomain's bounds (the whole mesh's) do not contain the subdomain's points");
  built.cellIds.assign(subdomain.cellIds.begin(), subdomain.cellIds.end());
  built.firstCellId = subdomain.firstCellId;
  built.domainBounds = subdomain.bounds;
}

Scene::Scene(const Scene& mesh, const FieldView& field, SceneArrays arrays) : mesh_(mesh.mesh_) {
  if (mesh_->onDevice)
    throw InvalidArgumentError(
        "a field update of a scene in GPU memory takes device arrays "
        "(InSituContext::shareField)");
  detail::checkField(field, mesh_->pointCount);
  takeField(field, arrays);
}

void Scene::takeField(const FieldView& field, SceneArrays arrays) {
  auto built = std::make_shared<Field>();
  built->name = field.name;
  detail::convertAllocationFailure(
      "the scene's copy of field '" + field.name + "' (" + std::to_string(field.values.count) +
          " values)",
      [&] { bytesConverted_ += floats(field.values, arrays, 0.0, built->values, built->own); });
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float v : built->values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  built->min = lo;
  built->max = hi;
  field_ = std::move(built);
  id_ = nextSceneId.fetch_add(1);
}

}  // namespace pbvr
