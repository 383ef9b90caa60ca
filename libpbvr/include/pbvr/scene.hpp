// pbvr: a validated mesh and field, ready to render.
//
// Building a Scene validates the view (see validateMesh), computes cell
// volumes in double and the bounding box, and gives the backends float
// coordinates, int32 indices and a float field:
//
// * SceneArrays::Copy (the default) converts every array into the Scene's own
//   memory: the view's arrays may be released afterwards.
// * SceneArrays::Borrow reads the arrays the backends can read as they are
//   (float32 with packed stride for x, y, z and the field; int32 tets) in
//   place, and converts only the others. Borrowed arrays must stay valid and
//   unchanged while the Scene (or a Scene made from it) is in use; a solver
//   that writes new values makes a new Scene for them (an update, below).
//
// bytesConverted() counts what was converted, so an in-situ caller can check
// that its layout was read in place (0 bytes).
//
// A field update, Scene(scene, field), shares the mesh's arrays, volumes and
// bounds with `scene` (same meshId(), new id()): backends keep what depends on
// the mesh and recompute only what depends on the field.
//
// A subdomain Scene (Scene(mesh, field, Subdomain)) is one process's part of
// a larger mesh that several render together (pbvr/mpi.hpp): its cells carry
// the global ids the whole mesh gives them, which key their random numbers,
// and its float coordinates are relative to the whole mesh's origin, so its
// cells draw exactly the particles the whole mesh's Scene draws for them.
//
// A Scene is immutable and may be shared by renderers and threads.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/exact_sum.hpp"
#include "pbvr/mesh.hpp"

namespace pbvr {

enum class SceneArrays { Copy, Borrow };

/// Where a Scene's cells sit in the whole mesh that several processes render.
struct Subdomain {
  /// The global id of each local cell (the whole mesh's index of it), or
  /// empty: firstCellId + the local index (a contiguous block of cells).
  std::span<const std::int64_t> cellIds;
  std::int64_t firstCellId = 0;
  /// The whole mesh's bounding box (of every point of every process): it
  /// places the float origin as the whole mesh's Scene places its own, and
  /// depth enhancement spans it. It must contain this part's points.
  Bounds bounds;
};

namespace detail {
class DeviceSceneBuilder;
}

class Scene {
 public:
  /// `fieldName` empty: the mesh's first field. Throws InvalidMeshError (see
  /// validateMesh; also for a mesh without fields or whose cells are all
  /// degenerate) and InvalidArgumentError when the mesh has more than
  /// 2^31 - 1 points or cells (the kernels index points with int32, which
  /// keeps a tet at 16 bytes).
  Scene(const TetMeshView& mesh, std::string_view fieldName,
        SceneArrays arrays = SceneArrays::Copy);

  /// One process's part of a larger mesh (see Subdomain and the top of this
  /// file). Throws as the constructor above, and InvalidArgumentError when
  /// cellIds has another length than the cells, a negative id, or the
  /// bounds do not contain the points. A part may have no volume (all
  /// degenerate cells) where the whole mesh has some.
  Scene(const TetMeshView& mesh, std::string_view fieldName, const Subdomain& subdomain,
        SceneArrays arrays = SceneArrays::Copy);

  /// A mesh without a field, to which Scene(scene, field) adds fields (the
  /// in-situ context's): validated as validateMesh does. A Renderer refuses
  /// to render it.
  Scene(const PointsView& points, const TetsView& tets, SceneArrays arrays = SceneArrays::Copy);

  /// A field update: `mesh`'s points, tets, volumes and bounds with the field
  /// `field` (one value per point, validated as validateMesh does). Throws
  /// InvalidMeshError for a bad field; `mesh` is unchanged either way.
  Scene(const Scene& mesh, const FieldView& field, SceneArrays arrays = SceneArrays::Copy);

  std::int64_t cellCount() const { return mesh_->cellCount; }
  std::int64_t pointCount() const { return mesh_->pointCount; }
  const MeshCheck& check() const { return mesh_->check; }
  const std::string& fieldName() const { return field_->name; }
  /// Minimum and maximum of the field over all points.
  float scalarMin() const { return field_->min; }
  float scalarMax() const { return field_->max; }
  /// In world coordinates, as the view's.
  const Bounds& bounds() const { return mesh_->bounds; }
  /// What px(), py() and pz() are relative to: (0, 0, 0), or, for a mesh whose
  /// centre is more than 16 of its radii from the origin, that centre (in
  /// double), so that a mesh at 1e7 or 1e15 keeps its shape in float; the
  /// renderers move the camera by the same amount. Such a mesh is always
  /// converted (bytesConverted counts it).
  const Vec3& origin() const { return mesh_->origin; }
  /// Sum of |V| over non-degenerate cells (V_grid of the seed's Eq. 1),
  /// rounded once from the exact sum, so that it does not depend on the
  /// order of the cells (a device scene's is summed on the GPU in double).
  double totalVolume() const { return mesh_->totalVolume; }
  /// The exact sum totalVolume() is rounded from: what processes add up to
  /// the whole mesh's V_grid (host scenes; empty for a device scene).
  const ExactSum& volumeSum() const { return mesh_->volumeSum; }
  /// The whole mesh's bounds: bounds(), or a subdomain's Subdomain::bounds.
  /// Depth enhancement spans them.
  const Bounds& domainBounds() const { return mesh_->domainBounds; }
  /// Global cell ids (Subdomain): per cell, or empty when they are
  /// firstCellId() + the local index (0 + index for a whole mesh).
  std::span<const std::int64_t> cellIds() const { return mesh_->cellIds; }
  std::int64_t firstCellId() const { return mesh_->firstCellId; }
  /// A number unique to this Scene object, so backends can cache uploads.
  std::uint64_t id() const { return id_; }
  /// Shared by a Scene and its field updates: backends keep mesh data per meshId.
  std::uint64_t meshId() const { return mesh_->id; }
  /// Bytes this Scene wrote converting the view's arrays into its own (the
  /// mesh's share is counted by the Scene that built the mesh, not by updates).
  std::int64_t bytesConverted() const { return bytesConverted_; }

  /// True for a Scene of arrays in GPU memory (the in-situ context builds
  /// them, with kernels, from a solver's device arrays): px() .. scalar() and
  /// deviceCellVolume() are device pointers, cellVolume() is empty, and only
  /// the CUDA backend renders it (the others throw InvalidArgumentError).
  bool onDevice() const { return mesh_->onDevice; }
  const double* deviceCellVolume() const { return mesh_->deviceVolume; }

  // Flat arrays the backends consume (host memory unless onDevice()).
  std::span<const float> px() const { return mesh_->px; }
  std::span<const float> py() const { return mesh_->py; }
  std::span<const float> pz() const { return mesh_->pz; }
  std::span<const std::int32_t> tets() const { return mesh_->tets; }  // 4 per cell
  std::span<const float> scalar() const { return field_->values; }
  /// |V| of each cell in double; 0 for degenerate cells.
  const std::vector<double>& cellVolume() const { return mesh_->cellVolume; }

 private:
  friend class detail::DeviceSceneBuilder;
  Scene() = default;  // for DeviceSceneBuilder

  struct Mesh {
    std::int64_t pointCount = 0;
    std::int64_t cellCount = 0;
    bool onDevice = false;
    const double* deviceVolume = nullptr;
    std::shared_ptr<void> deviceStorage;  // owns device arrays the spans may point to
    std::span<const float> px, py, pz;
    std::span<const std::int32_t> tets;
    std::vector<float> ownX, ownY, ownZ;  // where px.. point, unless borrowed
    std::vector<std::int32_t> ownTets;
    std::vector<double> cellVolume;
    double totalVolume = 0.0;
    ExactSum volumeSum;
    MeshCheck check;
    Bounds bounds, domainBounds;
    std::vector<std::int64_t> cellIds;
    std::int64_t firstCellId = 0;
    Vec3 origin{0.0, 0.0, 0.0};
    std::uint64_t id = 0;
  };

  struct Field {
    std::string name;
    std::span<const float> values;
    std::vector<float> own;  // where values point, unless borrowed
    std::shared_ptr<void> deviceStorage;
    float min = 0.0f, max = 0.0f;
  };

  void takeMesh(const TetMeshView& mesh, std::string_view fieldName, SceneArrays arrays,
                const Subdomain* subdomain = nullptr);
  void takeField(const FieldView& field, SceneArrays arrays);
  static void takeSubdomain(const Subdomain& subdomain, std::int64_t cells, Mesh& built);
  // Both shared, so that copies of a Scene (and updates) keep borrowed and
  // owned arrays alike valid.
  std::shared_ptr<const Mesh> mesh_;
  std::shared_ptr<const Field> field_;
  std::int64_t bytesConverted_ = 0;
  std::uint64_t id_ = 0;
};

}  // namespace pbvr
