// bench_vtk_peers: pbvr's scene in VTK's terms.
//
// The mesh, the TF and the camera are translated so that VTK renders what
// pbvr renders: the bounds and the scalar range are computed exactly as
// pbvr::Scene computes them, the TF's table entries become VTK control points
// one for one, and the camera is pbvr::Camera's eye, target, up, vertical field
// of view and near/far planes.
#pragma once

#include <cstddef>
#include <string>

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include "options.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/transfer_function.hpp"

class vtkCamera;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace pbvr::peers {

/// A mesh file read with VTK, ready for the unstructured-grid mappers.
struct PeerMesh {
  /// Tetrahedra only (vtkDataSetTriangleFilter, TetrahedraOnlyOn), with the
  /// field as the active point scalars.
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra;
  std::string fieldName;
  /// Of every point in the file, in double, as pbvr::Scene::bounds().
  Bounds bounds;
  /// Minimum and maximum of the field over every point after conversion to
  /// float, as pbvr::Scene::scalarMin/Max().
  float fieldMin = 0.0f;
  float fieldMax = 0.0f;
  vtkIdType fileCells = 0;
  vtkIdType points = 0;
};

/// Reads a .vtu (vtkXMLUnstructuredGridReader) or legacy .vtk
/// (vtkUnstructuredGridReader) file. `fieldName` empty: the file's active
/// point scalars, else its first one-component point array. Throws
/// std::runtime_error naming the file or the field.
PeerMesh readPeerMesh(const std::string& path, const std::string& fieldName);

/// What VTK was given for the TF.
struct VtkTransfer {
  /// What VTK's ScalarOpacityUnitDistance is set to.
  double unitDistance = 1.0;
  /// The VTK opacities are the attenuation values divided by this (>= 1), so
  /// that they stay within [0, 1] (the PT mapper stores them in 8 bits); the
  /// unit distance is divided by it too, which leaves value / unit distance,
  /// the attenuation VTK integrates, unchanged.
  double scale = 1.0;
  /// Control points VTK got: the table entries where the function bends.
  std::size_t controlPoints = 0;
};

/// pbvr's TF (its range already set) as a vtkVolumeProperty: table entry k
/// becomes an RGB and an opacity control point at s_k = min + k (max - min) /
/// (N - 1), RGB space, clamped outside the range, except entries within 1e-6
/// of the line between the kept entries around them (so a preset's linear
/// pieces cost VTK's integrators nothing); linear interpolation, no shading.
///
/// Every VTK 9.1 unstructured-grid mapper integrates the attenuation
/// opacity(s) / ScalarOpacityUnitDistance (checked on a slab of constant
/// opacity a and thickness L: 1 - exp(-a L / D), not 1 - (1 - a)^(L / D)).
/// With OpacityInput::Matched the opacity handed to VTK is therefore
/// -ln(1 - min(alpha_k, kMaxCorrectOpacity)): at every table entry VTK's
/// attenuation is pbvr's opacity-correct extinction -ln(1 - alpha) / D.
vtkSmartPointer<vtkVolumeProperty> makeVolumeProperty(const TransferFunction& tf,
                                                      double unitDistance, OpacityInput input,
                                                      VtkTransfer* transfer);

/// Sets position, focal point, view up, vertical view angle and the clipping
/// range from a perspective pbvr::Camera.
void applyCamera(const Camera& camera, vtkCamera* vtkCamera);

}  // namespace pbvr::peers
