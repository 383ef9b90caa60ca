// bench_vtk_peers: pbvr's scene in VTK's terms.
#include "vtk_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkVolumeProperty.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "pbvr/render_settings.hpp"

namespace pbvr::peers {

namespace {

vtkSmartPointer<vtkUnstructuredGrid> readGrid(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw std::runtime_error("cannot open the mesh " + path);
  const std::string extension = std::filesystem::path(path).extension().string();
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (extension == ".vtu") {
    auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    if (!reader->CanReadFile(path.c_str()))
      throw std::runtime_error(path + " is not a VTK XML unstructured grid");
    reader->SetFileName(path.c_str());
    reader->Update();
    grid = reader->GetOutput();
  } else if (extension == ".vtk") {
    auto reader = vtkSmartPointer<vtkUnstructuredGridReader>::New();
    reader->SetFileName(path.c_str());
    if (!reader->IsFileUnstructuredGrid())
      throw std::runtime_error(path + " is not a legacy VTK unstructured grid");
    reader->Update();
    grid = reader->GetOutput();
  } else {
    throw std::runtime_error(path + ": expected a .vtu or .vtk file");
  }
  if (grid == nullptr || grid->GetNumberOfPoints() == 0 || grid->GetNumberOfCells() == 0)
    throw std::runtime_error(path + " has no points or no cells");
  return grid;
}

vtkDataArray* chooseField(vtkUnstructuredGrid* grid, const std::string& fieldName,
                          const std::string& path) {
  vtkPointData* pointData = grid->GetPointData();
  const auto isScalarField = [](vtkDataArray* array) {
    return array != nullptr && array->GetName() != nullptr && array->GetNumberOfComponents() == 1;
  };
  if (fieldName.empty()) {
    if (isScalarField(pointData->GetScalars())) return pointData->GetScalars();
    for (int i = 0; i < pointData->GetNumberOfArrays(); ++i) {
      if (isScalarField(pointData->GetArray(i))) return pointData->GetArray(i);
    }
    throw std::runtime_error(path + " has no one-component point field");
  }
  if (vtkDataArray* array = pointData->GetArray(fieldName.c_str())) {
    if (!isScalarField(array))
      throw UsageError("--field '" + fieldName + "' has " +
                       std::to_string(array->GetNumberOfComponents()) +
                       " components; the mappers need one");
    return array;
  }
  std::string names;
  for (int i = 0; i < pointData->GetNumberOfArrays(); ++i) {
    const char* name = pointData->GetArrayName(i);
    if (name != nullptr) names += (names.empty() ? "" : ", ") + std::string(name);
  }
  throw UsageError("--field '" + fieldName + "' is not a point field of " + path +
                   " (point fields: " + names + ")");
}

// One table entry as VTK gets it: R, G, B and the (scaled) opacity.
struct ControlPoint {
  double s = 0.0;
  std::array<double, 4> value{};
};

// Keeps only the entries where the piecewise-linear function bends. Partial
// pre-integration splits every ray segment at every control point, so each
// one costs time; an entry dropped here is within kTolerance (a little above
// the float rounding of the table, whose values are in [0, 1]) of the chord
// that VTK interpolates instead, in every channel. One pass: for chords from
// the last kept entry (the anchor), the slopes that pass every entry since
// lie in one interval per channel; the chord to the next entry must fit all
// four, else the entry before it is kept and becomes the anchor.
std::vector<ControlPoint> dropCollinear(const std::vector<ControlPoint>& points) {
  constexpr double kTolerance = 1e-6;
  std::vector<ControlPoint> kept{points.front()};
  std::size_t anchor = 0;
  std::array<double, 4> lowSlope{}, highSlope{};
  const auto restart = [&] {
    lowSlope.fill(-std::numeric_limits<double>::infinity());
    highSlope.fill(std::numeric_limits<double>::infinity());
  };
  restart();
  for (std::size_t next = 1; next < points.size(); ++next) {
    const auto slope = [&](std::size_t to, int channel, double offset) {
      return (points[to].value[channel] + offset - points[anchor].value[channel]) /
             (points[to].s - points[anchor].s);
    };
    bool fits = true;
    for (int c = 0; c < 4; ++c) {
      const double chord = slope(next, c, 0.0);
      fits = fits && chord >= lowSlope[c] && chord <= highSlope[c];
    }
    if (!fits) {
      anchor = next - 1;
      kept.push_back(points[anchor]);
      restart();
    }
    for (int c = 0; c < 4; ++c) {
      lowSlope[c] = std::max(lowSlope[c], slope(next, c, -kTolerance));
      highSlope[c] = std::min(highSlope[c], slope(next, c, kTolerance));
    }
  }
  kept.push_back(points.back());
  return kept;
}

}  // namespace

PeerMesh readPeerMesh(const std::string& path, const std::string& fieldName) {
  const vtkSmartPointer<vtkUnstructuredGrid> grid = readGrid(path);
  vtkDataArray* field = chooseField(grid, fieldName, path);

  PeerMesh mesh;
  mesh.fieldName = field->GetName();
  mesh.fileCells = grid->GetNumberOfCells();
  mesh.points = grid->GetNumberOfPoints();
  // pbvr::Scene takes the box of all points, used by a cell or not, and the
  // range of the field after its conversion to float.
  double box[6];
  grid->GetPoints()->GetBounds(box);
  mesh.bounds = {{box[0], box[2], box[4]}, {box[1], box[3], box[5]}};
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (vtkIdType point = 0; point < field->GetNumberOfTuples(); ++point) {
    const auto value = static_cast<float>(field->GetComponent(point, 0));
    low = std::min(low, value);
    high = std::max(high, value);
  }
  if (!(std::isfinite(low) && std::isfinite(high)))
    throw std::runtime_error("field '" + mesh.fieldName + "' of " + path + " is not finite");
  mesh.fieldMin = low;
  mesh.fieldMax = high;

  grid->GetPointData()->SetActiveScalars(mesh.fieldName.c_str());
  auto tetrahedralize = vtkSmartPointer<vtkDataSetTriangleFilter>::New();
  tetrahedralize->SetInputData(grid);
  tetrahedralize->TetrahedraOnlyOn();
  tetrahedralize->Update();
  mesh.tetrahedra = tetrahedralize->GetOutput();
  if (mesh.tetrahedra->GetNumberOfCells() == 0)
    throw std::runtime_error(path + " has no 3D cells to render");
  mesh.tetrahedra->GetPointData()->SetActiveScalars(mesh.fieldName.c_str());
  return mesh;
}

vtkSmartPointer<vtkVolumeProperty> makeVolumeProperty(const TransferFunction& tf,
                                                      double unitDistance, OpacityInput input,
                                                      VtkTransfer* transfer) {
  const std::vector<Rgba>& table = tf.table();
  std::vector<ControlPoint> points(table.size());
  const double low = tf.rangeMin(), high = tf.rangeMax();
  const double last = static_cast<double>(table.size() - 1);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double alpha = std::min(table[k].a, kMaxCorrectOpacity);
    // The last entry sits exactly on the range's end, not a rounding off it.
    points[k] = {k + 1 == table.size() ? high : low + static_cast<double>(k) * (high - low) / last,
                 {table[k].r, table[k].g, table[k].b,
                  input == OpacityInput::Matched ? -std::log1p(-alpha) : alpha}};
  }
  double scale = 1.0;
  for (const ControlPoint& point : points) scale = std::max(scale, point.value[3]);
  for (ControlPoint& point : points) point.value[3] /= scale;
  points = dropCollinear(points);

  auto color = vtkSmartPointer<vtkColorTransferFunction>::New();
  color->SetColorSpaceToRGB();
  color->ClampingOn();
  auto scalarOpacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
  scalarOpacity->ClampingOn();
  for (const ControlPoint& point : points) {
    color->AddRGBPoint(point.s, point.value[0], point.value[1], point.value[2]);
    scalarOpacity->AddPoint(point.s, point.value[3]);
  }

  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(scalarOpacity);
  property->SetScalarOpacityUnitDistance(unitDistance / scale);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();
  property->IndependentComponentsOn();
  *transfer = {unitDistance / scale, scale, points.size()};
  return property;
}

void applyCamera(const Camera& camera, vtkCamera* vtkCamera) {
  vtkCamera->ParallelProjectionOff();
  vtkCamera->UseHorizontalViewAngleOff();
  vtkCamera->SetPosition(camera.eye.data());
  vtkCamera->SetFocalPoint(camera.target.data());
  vtkCamera->SetViewUp(camera.up.data());
  vtkCamera->SetViewAngle(camera.fovYDegrees);
  vtkCamera->SetClippingRange(camera.nearPlane, camera.farPlane);
}

}  // namespace pbvr::peers
