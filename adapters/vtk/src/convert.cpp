// fromVtk: VTK unstructured grids to a VtkTetMesh.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <vtkAOSDataArrayTemplate.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include "allocation_failure.hpp"
#include "blocks.hpp"
#include "cell_split.hpp"
#include "field_selector.hpp"
#include "pbvr/vtk/convert.hpp"

namespace pbvr::vtk {

using detail::Block;
using detail::CellSplitter;
using detail::FieldRequest;
using detail::Pick;
using detail::Shape;

namespace {

// A field's value at one tuple of its array.
double pickValue(vtkDataArray* array, vtkIdType tuple, const FieldRequest& request) {
  switch (request.pick) {
    case Pick::Component:
      return array->GetComponent(tuple, request.component);
    case Pick::Magnitude: {
      double sum = 0.0;
      for (int c = 0; c < request.components; ++c) {
        const double value = array->GetComponent(tuple, c);
        sum += value * value;
      }
      return std::sqrt(sum);
    }
  }
  return 0.0;
}

template <typename T>
const T* aosPointer(vtkDataArray* array) {
  auto* typed = vtkArrayDownCast<vtkAOSDataArrayTemplate<T>>(array);
  return typed != nullptr ? typed->GetPointer(0) : nullptr;
}

// The view of one component of an AOS float/double array, or none.
std::optional<ArrayView> sharedComponent(vtkDataArray* array, int component) {
  const std::int64_t count = array->GetNumberOfTuples();
  const std::int64_t components = array->GetNumberOfComponents();
  if (const float* values = aosPointer<float>(array))
    return ArrayView::of(values + component, count, components * std::int64_t{sizeof(float)});
  if (const double* values = aosPointer<double>(array))
    return ArrayView::of(values + component, count, components * std::int64_t{sizeof(double)});
  return std::nullopt;
}

std::string countsText(std::int64_t count, const char* what) {
  return std::to_string(count) + " " + what;
}

}  // namespace

// Builds a VtkTetMesh in steps; a friend of VtkTetMesh so that the mesh's
// storage is filled in place (the view then points into it).
class MeshBuilder {
 public:
  MeshBuilder(vtkDataObject* data, const ConvertOptions& options)
      : options_(options), grids_(detail::collectGrids(data)) {
    mesh_.source_ = data;
  }

  VtkTetMesh build() {
    classifyCells();
    resolveFields();
    splitCells();
    perTet_ = options_.cellData == CellDataMode::PerCellConstant &&
              std::any_of(requests_.begin(), requests_.end(),
                          [](const FieldRequest& r) { return r.cellData; });
    buildPoints();
    for (const FieldRequest& request : requests_) buildField(request);
    finish();
    return std::move(mesh_);
  }

 private:
  ConversionReport& report() { return mesh_.report_; }
  const ConversionReport& report() const { return mesh_.report_; }

  void classifyCells() {
    for (vtkUnstructuredGrid* grid : grids_) {
      const detail::CellCensus census = detail::countCells(grid);
      for (const auto& [type, count] : census.byType) report().cellsByType[type] += count;
      report().ignored0D += census.byDimension[0];
      report().ignored1D += census.byDimension[1];
      report().ignored2D += census.byDimension[2];
      report().ignoredUnsupported3D += census.unsupported3D;
      report().cells3D += census.splittable;
      expectedTets_ += census.tetsIfDistinct;
    }
    blocks_ = detail::blocksWith3DCells(grids_);
    report().blocks = static_cast<std::int64_t>(blocks_.size());
    for (const Block& block : blocks_) report().sourcePoints += block.grid->GetNumberOfPoints();
    if (blocks_.empty()) {
      std::string ignored = countsText(report().ignored2D, "2D") + ", " +
                            countsText(report().ignored1D, "1D") + ", " +
                            countsText(report().ignored0D, "0D");
      if (report().ignoredUnsupported3D > 0)
        ignored += ", " + countsText(report().ignoredUnsupported3D, "unsupported 3D");
      throw InvalidMeshError("the grid has no 3D cells (" + ignored + " cells ignored)");
    }
  }

  void resolveFields() {
    if (!options_.fields) {
      requests_ = detail::everyArray(blocks_);
      return;
    }
    for (const std::string& selector : *options_.fields) {
      const bool duplicate = std::any_of(requests_.begin(), requests_.end(),
                                         [&](const FieldRequest& r) { return r.name == selector; });
      if (!duplicate) requests_.push_back(detail::resolveSelector(selector, blocks_));
    }
  }

  void splitCells() {
    mesh_.tets_.reserve(4 * static_cast<std::size_t>(expectedTets_));
    mesh_.sourceCell_.reserve(static_cast<std::size_t>(expectedTets_));
    CellSplitter splitter(mesh_.tets_);
    for (const Block& block : blocks_) {
      vtkUnstructuredGrid* grid = block.grid;
      const unsigned char* types = grid->GetCellTypesArray()->GetPointer(0);
      auto cells = vtkSmartPointer<vtkCellArrayIterator>::Take(grid->GetCells()->NewIterator());
      vtkIdType cellId = 0;
      for (cells->GoToFirstCell(); !cells->IsDoneWithTraversal(); cells->GoToNextCell(), ++cellId) {
        const Shape shape = detail::shapeOf(types[cellId]);
        if (shape == Shape::None) continue;
        int added = 0;
        if (shape == Shape::Polyhedron) {
          vtkIdType faceCount = 0;
          const vtkIdType* faceStream = nullptr;
          grid->GetFaceStream(cellId, faceCount, faceStream);
          added = splitter.splitPolyhedron(faceStream, faceCount, block.pointOffset);
        } else {
          vtkIdType pointCount = 0;
          const vtkIdType* ids = nullptr;
          cells->GetCurrentCell(pointCount, ids);
          added = splitter.split(shape, ids, block.pointOffset);
        }
        mesh_.sourceCell_.insert(mesh_.sourceCell_.end(), static_cast<std::size_t>(added),
                                 block.cellOffset + cellId);
      }
    }
    report().collapsedTetsSkipped = splitter.collapsedSkipped();
    report().tets = static_cast<std::int64_t>(mesh_.sourceCell_.size());
    if (report().tets == 0)
      throw InvalidMeshError("the grid's " + std::to_string(report().cells3D) +
                             " 3D cells are all collapsed: they yield no tets");
  }

  void buildPoints() {
    const std::int64_t tetCount = report().tets;
    if (perTet_) {
      report().pointsPerTet = true;
      mesh_.ownedXyz_.resize(12 * static_cast<std::size_t>(tetCount));
      for (std::size_t corner = 0; corner < mesh_.tets_.size(); ++corner) {
        const std::int64_t point = mesh_.tets_[corner];
        const Block& block = detail::blockOfPoint(blocks_, point);
        block.grid->GetPoint(point - block.pointOffset, &mesh_.ownedXyz_[3 * corner]);
      }
      originalTets_ = std::move(mesh_.tets_);
      mesh_.tets_.resize(originalTets_.size());
      for (std::size_t corner = 0; corner < mesh_.tets_.size(); ++corner)
        mesh_.tets_[corner] = static_cast<std::int64_t>(corner);
      mesh_.view_.points = PointsView::interleaved(mesh_.ownedXyz_.data(), 4 * tetCount);
    } else if (blocks_.size() == 1 && sharePoints(blocks_.front().grid)) {
      report().pointsShared = true;
    } else {
      mesh_.ownedXyz_.resize(3 * static_cast<std::size_t>(report().sourcePoints));
      for (const Block& block : blocks_) {
        const vtkIdType count = block.grid->GetNumberOfPoints();
        for (vtkIdType p = 0; p < count; ++p)
          block.grid->GetPoint(p, &mesh_.ownedXyz_[3 * (block.pointOffset + p)]);
      }
      mesh_.view_.points = PointsView::interleaved(mesh_.ownedXyz_.data(), report().sourcePoints);
    }
    mesh_.view_.tets = TetsView::of(mesh_.tets_.data(), tetCount);
  }

  bool sharePoints(vtkUnstructuredGrid* grid) {
    vtkDataArray* xyz = grid->GetPoints()->GetData();
    const std::int64_t count = grid->GetNumberOfPoints();
    if (const float* values = aosPointer<float>(xyz)) {
      mesh_.view_.points = PointsView::interleaved(values, count);
      return true;
    }
    if (const double* values = aosPointer<double>(xyz)) {
      mesh_.view_.points = PointsView::interleaved(values, count);
      return true;
    }
    return false;
  }

  void buildField(const FieldRequest& request) {
    if (!perTet_ && !request.cellData && blocks_.size() == 1 && request.pick == Pick::Component) {
      vtkDataArray* array = request.arrayIn(blocks_.front());
      if (const std::optional<ArrayView> shared = sharedComponent(array, request.component)) {
        mesh_.view_.fields.push_back({request.name, *shared});
        report().sharedFields.push_back(request.name);
        return;
      }
    }
    std::vector<double> values;
    if (perTet_) {
      values = request.cellData ? cellValuesPerTet(request) : pointValuesPerTet(request);
    } else {
      values = request.cellData ? averagedCellValues(request) : pointValues(request);
    }
    mesh_.ownedFields_.push_back(std::move(values));
    const std::vector<double>& stored = mesh_.ownedFields_.back();
    mesh_.view_.fields.push_back(
        {request.name, ArrayView::of(stored.data(), static_cast<std::int64_t>(stored.size()))});
  }

  std::vector<double> pointValues(const FieldRequest& request) const {
    std::vector<double> values(static_cast<std::size_t>(report().sourcePoints));
    for (const Block& block : blocks_) {
      vtkDataArray* array = request.arrayIn(block);
      const vtkIdType count = block.grid->GetNumberOfPoints();
      for (vtkIdType p = 0; p < count; ++p)
        values[block.pointOffset + p] = pickValue(array, p, request);
    }
    return values;
  }

  std::vector<double> pointValuesPerTet(const FieldRequest& request) const {
    std::vector<double> values(originalTets_.size());
    for (std::size_t corner = 0; corner < originalTets_.size(); ++corner) {
      const Block& block = detail::blockOfPoint(blocks_, originalTets_[corner]);
      values[corner] =
          pickValue(request.arrayIn(block), originalTets_[corner] - block.pointOffset, request);
    }
    return values;
  }

  std::vector<double> cellValuesPerTet(const FieldRequest& request) const {
    std::vector<double> values(originalTets_.size());
    for (std::size_t tet = 0; tet < mesh_.sourceCell_.size(); ++tet) {
      const std::int64_t cell = mesh_.sourceCell_[tet];
      const Block& block = detail::blockOfCell(blocks_, cell);
      std::fill_n(values.begin() + 4 * static_cast<std::ptrdiff_t>(tet), 4,
                  pickValue(request.arrayIn(block), cell - block.cellOffset, request));
    }
    return values;
  }

  // The plain mean over the 3D cells at each point. Points of no 3D cell take
  // the smallest mean, so that they do not widen the field's range.
  std::vector<double> averagedCellValues(const FieldRequest& request) const {
    const auto pointCount = static_cast<std::size_t>(report().sourcePoints);
    std::vector<double> sum(pointCount, 0.0);
    std::vector<std::int32_t> cellCount(pointCount, 0);
    for (const Block& block : blocks_) {
      vtkDataArray* array = request.arrayIn(block);
      detail::forEachSplitCell(block.grid, [&](vtkIdType cellId, const vtkIdType* points, int n) {
        const double value = pickValue(array, cellId, request);
        for (int i = 0; i < n; ++i) {
          // A collapsed cell names a point more than once; it counts once.
          if (std::find(points, points + i, points[i]) != points + i) continue;
          const auto point = static_cast<std::size_t>(block.pointOffset + points[i]);
          sum[point] += value;
          ++cellCount[point];
        }
      });
    }
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < pointCount; ++p) {
      if (cellCount[p] == 0) continue;
      sum[p] /= cellCount[p];
      smallest = std::min(smallest, sum[p]);
    }
    for (std::size_t p = 0; p < pointCount; ++p)
      if (cellCount[p] == 0) sum[p] = smallest;
    return sum;
  }

  void finish() {
    const MeshCheck check = validateMesh(mesh_.view_);
    report().degenerateTets = check.degenerateCells;
    report().negativeTets = check.negativeCells;
  }

  const ConvertOptions& options_;
  std::vector<vtkUnstructuredGrid*> grids_;
  std::vector<Block> blocks_;
  std::vector<FieldRequest> requests_;
  std::int64_t expectedTets_ = 0;
  bool perTet_ = false;
  // With PerCellConstant: the tets over the source points, before duplication.
  std::vector<std::int64_t> originalTets_;
  VtkTetMesh mesh_;
};

VtkTetMesh::VtkTetMesh() = default;
VtkTetMesh::~VtkTetMesh() = default;
VtkTetMesh::VtkTetMesh(VtkTetMesh&&) noexcept = default;
VtkTetMesh& VtkTetMesh::operator=(VtkTetMesh&&) noexcept = default;

TetMesh VtkTetMesh::toTetMesh() const {
  const std::int64_t points = view_.points.count();
  const std::string what = "the double-precision copy of the mesh (" + std::to_string(points) +
                           " points, " + std::to_string(view_.tets.cellCount) + " tets)";
  return pbvr::detail::convertAllocationFailure(what, [&] {
    TetMesh mesh;
    mesh.xyz.resize(3 * static_cast<std::size_t>(points));
    for (std::int64_t p = 0; p < points; ++p) {
      mesh.xyz[3 * p] = view_.points.x.at(p);
      mesh.xyz[3 * p + 1] = view_.points.y.at(p);
      mesh.xyz[3 * p + 2] = view_.points.z.at(p);
    }
    mesh.tets = tets_;
    for (const FieldView& field : view_.fields) {
      TetMesh::Field copy{field.name, std::vector<double>(static_cast<std::size_t>(points))};
      for (std::int64_t p = 0; p < points; ++p) copy.values[p] = field.values.at(p);
      mesh.fields.push_back(std::move(copy));
    }
    return mesh;
  });
}

VtkTetMesh fromVtk(vtkDataObject* data, const ConvertOptions& options) {
  return pbvr::detail::convertAllocationFailure("the tet mesh converted from VTK data",
                                                [&] { return MeshBuilder(data, options).build(); });
}

std::string cellTypeName(int vtkCellType) {
  const char* name = vtkCellTypes::GetClassNameFromTypeId(vtkCellType);
  std::string text = name != nullptr ? name : "";
  if (text.starts_with("vtk")) text.erase(0, 3);
  return text.empty() ? "type " + std::to_string(vtkCellType) : text;
}

}  // namespace pbvr::vtk
