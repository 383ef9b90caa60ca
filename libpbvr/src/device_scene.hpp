// pbvr: Scenes of arrays in GPU memory, built by kernels where the arrays are
// (cuda/device_scene.cu; without CUDA, every call throws UnsupportedError).
//
// The same checks and derived data as a host Scene (validateMesh's errors,
// volumes in double with the same degeneracy test, bounds, the field's
// range), computed on the device: only a few scalars come back to the host.
// Layouts the kernels read (packed float32 x, y, z and field, int32 tets) are
// read in place; others are converted on the device into the Scene's own
// GPU memory and counted in bytesConverted(). The volumes (8 bytes a cell)
// are always the Scene's own.
#pragma once

#include "pbvr/mesh.hpp"
#include "pbvr/scene.hpp"

namespace pbvr::detail {

class DeviceSceneBuilder {
 public:
  /// A mesh-only Scene; every array in GPU memory of the current device.
  /// Throws InvalidMeshError as validateMesh does.
  static Scene mesh(const PointsView& points, const TetsView& tets);
  /// `mesh` (a device Scene) with `field`, in GPU memory; `copy`: into the
  /// Scene's own memory even when it could be read in place (a snapshot).
  /// Throws InvalidMeshError.
  static Scene withField(const Scene& mesh, const FieldView& field, bool copy = false);
};

}  // namespace pbvr::detail
