#include "pbvr/scene.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "allocation_failure.hpp"
#include "mesh_analysis.hpp"
#include "pbvr/error.hpp"

namespace pbvr {
namespace {
std::atomic<std::uint64_t> nextSceneId{1};
}

Scene::Scene(const TetMeshView& mesh, std::string_view fieldName) {
  if (fieldName.empty()) {
    if (mesh.fields.empty()) throw InvalidMeshError("the mesh has no fields to render");
    fieldName = mesh.fields.front().name;
  }
  fieldName_ = std::string(fieldName);
  const std::int64_t points = mesh.points.count();
  if (points > std::numeric_limits<std::int32_t>::max() ||
      mesh.tets.cellCount > std::numeric_limits<std::int32_t>::max())
    throw InvalidArgumentError("meshes with more than 2^31 - 1 points or cells are not supported");
  // About 4 floats per point, 4 indices and a volume per cell, and the
  // analysis's scratch: the size the message quotes.
  const std::int64_t bytes = points * 16 + mesh.tets.cellCount * 24;
  detail::convertAllocationFailure(
      "the scene's copy of the mesh (" + std::to_string(points) + " points, " +
          std::to_string(mesh.tets.cellCount) + " cells, about " + std::to_string(bytes >> 20) +
          " MiB)",
      [&] {
        check_ = detail::analyzeMesh(mesh, fieldName_, &cellVolume_);

        px_.resize(static_cast<std::size_t>(points));
        py_.resize(px_.size());
        pz_.resize(px_.size());
        scalar_.resize(px_.size());
        const FieldView& field = *mesh.findField(fieldName_);
        double lo[3] = {std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity()};
        double hi[3] = {-lo[0], -lo[1], -lo[2]};
        float smin = std::numeric_limits<float>::infinity(), smax = -smin;
        for (std::int64_t p = 0; p < points; ++p) {
          const double c[3] = {mesh.points.x.at(p), mesh.points.y.at(p), mesh.points.z.at(p)};
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], c[k]);
            hi[k] = std::max(hi[k], c[k]);
          }
          const auto i = static_cast<std::size_t>(p);
          px_[i] = static_cast<float>(c[0]);
          py_[i] = static_cast<float>(c[1]);
          pz_[i] = static_cast<float>(c[2]);
          scalar_[i] = static_cast<float>(field.values.at(p));
          smin = std::min(smin, scalar_[i]);
          smax = std::max(smax, scalar_[i]);
        }
        bounds_ = {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
        scalarMin_ = smin;
        scalarMax_ = smax;

        const std::int64_t cells = mesh.tets.cellCount;
        tets_.resize(static_cast<std::size_t>(4 * cells));
        for (std::int64_t c = 0; c < cells; ++c)
          for (int corner = 0; corner < 4; ++corner)
            tets_[static_cast<std::size_t>(4 * c + corner)] =
                static_cast<std::int32_t>(mesh.tets.index(c, corner));
      });
  for (double v : cellVolume_) totalVolume_ += v;
  if (!(totalVolume_ > 0.0)) throw InvalidMeshError("every cell of the mesh is degenerate");
  id_ = nextSceneId.fetch_add(1);
}

}  // namespace pbvr
