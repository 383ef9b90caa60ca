// pbvr: mesh validation that also yields cell volumes (used by Scene).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/mesh.hpp"

namespace pbvr::detail {

/// validateMesh; when `volumes` is not null it receives |V| per cell in double
/// (0 for degenerate cells).
/// The checks of an array's type (float or double), count, pointer and
/// stride that validateMesh makes; `what` names it in the message.
void checkArray(const ArrayView& array, const std::string& what, std::int64_t expectedCount);

/// The checks validateMesh makes of one field of a mesh of `points` points.
void checkField(const FieldView& field, std::int64_t points);

MeshCheck analyzeMesh(const TetMeshView& mesh, std::string_view fieldName,
                      std::vector<double>* volumes);

/// What a scene's float points are relative to (Scene::origin()), host or
/// device: (0, 0, 0), or the centre of `bounds` (the whole mesh's) when it
/// lies more than 16 of its radii from the origin. Far from the origin
/// against its size a mesh loses its shape in float (a unit box at 1e7 has
/// 1-unit steps) and the projection cancels digits.
Vec3 floatOrigin(const Bounds& bounds);

}  // namespace pbvr::detail
