// writeVtu: a pbvr mesh as VTK XML, so results open in ParaView.
#include <set>
#include <string>

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "allocation_failure.hpp"
#include "pbvr/error.hpp"
#include "pbvr/vtk/io.hpp"
#include "vtk_messages.hpp"

namespace pbvr::vtk {
namespace {

// A VTK array of `components` components holding `arrays` interleaved; float
// when every input is float, double otherwise.
vtkSmartPointer<vtkDataArray> toVtkArray(std::initializer_list<const ArrayView*> arrays,
                                         std::int64_t count) {
  bool allFloat = true;
  for (const ArrayView* array : arrays) allFloat = allFloat && array->type == ValueType::Float32;
  vtkSmartPointer<vtkDataArray> out;
  if (allFloat) {
    out = vtkSmartPointer<vtkFloatArray>::New();
  } else {
    out = vtkSmartPointer<vtkDoubleArray>::New();
  }
  const int components = static_cast<int>(arrays.size());
  out->SetNumberOfComponents(components);
  out->SetNumberOfTuples(count);
  for (std::int64_t i = 0; i < count; ++i) {
    int component = 0;
    for (const ArrayView* array : arrays) out->SetComponent(i, component++, array->at(i));
  }
  return out;
}

void checkWritable(const TetMeshView& mesh) {
  validateMesh(mesh);
  std::set<std::string> names;
  for (const FieldView& field : mesh.fields) {
    if (field.name.empty()) throw InvalidMeshError("a field has an empty name");
    if (!names.insert(field.name).second)
      throw InvalidMeshError("two fields are called '" + field.name + "'");
    if (field.values.count != mesh.points.count()) {
      throw InvalidMeshError("field '" + field.name + "' has " +
                             std::to_string(field.values.count) + " values, expected " +
                             std::to_string(mesh.points.count()));
    }
    if (field.values.type != ValueType::Float32 && field.values.type != ValueType::Float64)
      throw InvalidMeshError("field '" + field.name + "': values must be float or double");
  }
}

vtkSmartPointer<vtkUnstructuredGrid> toGrid(const TetMeshView& mesh) {
  const std::int64_t pointCount = mesh.points.count();
  const std::int64_t tetCount = mesh.tets.cellCount;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(toVtkArray({&mesh.points.x, &mesh.points.y, &mesh.points.z}, pointCount));

  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(tetCount + 1);
  connectivity->SetNumberOfValues(4 * tetCount);
  for (std::int64_t tet = 0; tet <= tetCount; ++tet) offsets->SetValue(tet, 4 * tet);
  for (std::int64_t tet = 0; tet < tetCount; ++tet)
    for (int corner = 0; corner < 4; ++corner)
      connectivity->SetValue(4 * tet + corner, mesh.tets.index(tet, corner));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);

  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->SetCells(VTK_TETRA, cells);
  for (const FieldView& field : mesh.fields) {
    vtkSmartPointer<vtkDataArray> values = toVtkArray({&field.values}, pointCount);
    values->SetName(field.name.c_str());
    grid->GetPointData()->AddArray(values);
  }
  return grid;
}

}  // namespace

void writeVtu(const std::string& path, const TetMeshView& mesh) {
  checkWritable(mesh);
  pbvr::detail::convertAllocationFailure("the VTK grid written to '" + path + "'", [&] {
    const vtkSmartPointer<vtkUnstructuredGrid> grid = toGrid(mesh);
    const detail::MessageCapture capture;
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw bytes: smaller and faster than base64
    const int written = writer->Write();
    if (written != 1 || writer->GetErrorCode() != 0 || !capture.errors().empty())
      throw FileError("cannot write '" + path + "': " + capture.firstMessage("the writer failed"));
  });
}

void writeVtu(const std::string& path, const TetMesh& mesh) {
  writeVtu(path, mesh.view());
}

}  // namespace pbvr::vtk
