// pbvr-render: VTK files through the VTK adapter.
#include <string>
#include <vector>

#include "mesh_input.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"

namespace pbvr::cli {
namespace {

pbvr::vtk::VtkTetMesh convert(const Options& options, vtkDataObject* data,
                              std::vector<std::string> fields) {
  pbvr::vtk::ConvertOptions convertOptions;
  convertOptions.fields = std::move(fields);
  convertOptions.cellData = options.cellData == CellData::Constant
                                ? pbvr::vtk::CellDataMode::PerCellConstant
                                : pbvr::vtk::CellDataMode::AverageToPoints;
  try {
    return pbvr::vtk::fromVtk(data, convertOptions);
  } catch (const pbvr::vtk::UnknownFieldError& error) {
    throw UsageError("--field: " + options.meshPath + ": " + error.what());
  } catch (const InvalidMeshError& error) {
    throw InvalidMeshError(options.meshPath + ": " + error.what());
  }
}

ArraySummary toSummary(const pbvr::vtk::ArrayInfo& info) {
  return {info.name, info.valueType, info.components, info.ranges};
}

}  // namespace

bool readsWithVtk(const std::string& path) {
  return pbvr::vtk::isVtkFile(path);
}

TetMesh loadVtkMesh(const Options& options) {
  const vtkSmartPointer<vtkDataObject> data = pbvr::vtk::readDataObject(options.meshPath);
  std::vector<std::string> fields;
  if (!options.fieldName.empty()) {
    fields.push_back(options.fieldName);
  } else if (const auto arrays = pbvr::vtk::listArrays(data); !arrays.empty()) {
    fields.push_back(arrays.front().name);
  }
  return convert(options, data, std::move(fields)).toTetMesh();
}

MeshSummary summarizeVtkMesh(const Options& options) {
  const vtkSmartPointer<vtkDataObject> data = pbvr::vtk::readDataObject(options.meshPath);
  const pbvr::vtk::VtkTetMesh mesh = convert(options, data, {});
  const pbvr::vtk::ConversionReport& report = mesh.report();
  MeshSummary summary;
  summary.path = options.meshPath;
  summary.points = report.sourcePoints;
  for (const auto& [type, count] : report.cellsByType)
    summary.cellsByType.emplace_back(pbvr::vtk::cellTypeName(type), count);
  summary.ignored0D = report.ignored0D;
  summary.ignored1D = report.ignored1D;
  summary.ignored2D = report.ignored2D;
  summary.ignoredOther = report.ignoredUnsupported3D;
  summary.tets = report.tets;
  summary.collapsedSkipped = report.collapsedTetsSkipped;
  summary.degenerateTets = report.degenerateTets;
  for (const pbvr::vtk::ArrayInfo& info : pbvr::vtk::listArrays(data))
    (info.cellData ? summary.cellArrays : summary.pointArrays).push_back(toSummary(info));
  return summary;
}

}  // namespace pbvr::cli
