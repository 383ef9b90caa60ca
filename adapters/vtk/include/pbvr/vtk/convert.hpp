// pbvr::vtk: VTK unstructured grids in memory to pbvr tetrahedral meshes.
//
// fromVtk() splits every 3D cell of a vtkUnstructuredGrid (or of every grid in
// a vtkMultiBlockDataSet / vtkPartitionedDataSet(Collection)) into tetrahedra
// and picks point and cell arrays as per-vertex fields. The split rule, the
// field selectors and what is copied are documented in adapters/vtk/README.md.
//
// All memory is host memory. Functions here are not thread-safe with respect to
// the same VTK object (VTK caches ranges and cell iterators inside its arrays);
// distinct objects may be converted concurrently.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vtkDataObject.h>
#include <vtkSmartPointer.h>

#include "pbvr/error.hpp"
#include "pbvr/mesh.hpp"

namespace pbvr::vtk {

/// How cell arrays become per-vertex fields (pbvr meshes carry per-vertex fields only).
enum class CellDataMode {
  /// Default: each point gets the plain mean of the values of the 3D cells it
  /// belongs to. Points are shared; the mesh keeps its size.
  AverageToPoints,
  /// Every output tet gets four points of its own, all carrying its source
  /// cell's value, so the field is constant per cell (and jumps across faces).
  /// Only applies when a cell array is selected; it multiplies the points.
  PerCellConstant,
};

struct ConvertOptions {
  /// Field selectors (see README): "NAME" (a scalar, or the magnitude of a
  /// vector array), "NAME:magnitude", "NAME:0", "NAME:x"/"y"/"z". Point arrays
  /// are looked up before cell arrays. Each field of the result is named by
  /// its selector. Unset: every point and cell array, vectors by magnitude.
  /// Empty: no fields (geometry only).
  std::optional<std::vector<std::string>> fields;
  CellDataMode cellData = CellDataMode::AverageToPoints;
};

/// What a conversion found and did. Cell counts cover every grid of the input;
/// `blocks` and `sourcePoints` only the grids that have 3D cells (the others
/// contribute nothing to the mesh).
struct ConversionReport {
  std::int64_t blocks = 0;        // unstructured grids with at least one 3D cell
  std::int64_t sourcePoints = 0;  // points of those grids
  /// Every cell of every grid by VTK cell type (vtkCellType.h), 2D and 1D included.
  std::map<int, std::int64_t> cellsByType;
  std::int64_t cells3D = 0;  // cells split into tets
  std::int64_t ignored0D = 0, ignored1D = 0, ignored2D = 0;
  /// 3D cells of a type without a split (vtkConvexPointSet): left out.
  std::int64_t ignoredUnsupported3D = 0;
  std::int64_t tets = 0;
  /// Tets of a split whose vertices would repeat (cells with repeated point
  /// ids, such as a hexahedron collapsed into a wedge): left out, volume 0.
  std::int64_t collapsedTetsSkipped = 0;
  /// Output tets that validateMesh counts as degenerate (they get no particles),
  /// and negatively oriented ones (they render like any other).
  std::int64_t degenerateTets = 0;
  std::int64_t negativeTets = 0;
  /// The view's points point into the vtkPoints array (no copy).
  bool pointsShared = false;
  /// PerCellConstant made four points per tet.
  bool pointsPerTet = false;
  /// Names of the fields whose values the view reads from VTK arrays directly.
  std::vector<std::string> sharedFields;
};

/// A tet mesh made from VTK data. Holds a reference to the VTK object, so the
/// arrays the view points into stay alive as long as this object; the VTK data
/// must not be modified meanwhile. Movable (the view stays valid), not copyable.
class VtkTetMesh {
 public:
  VtkTetMesh();
  ~VtkTetMesh();
  VtkTetMesh(VtkTetMesh&&) noexcept;
  VtkTetMesh& operator=(VtkTetMesh&&) noexcept;
  VtkTetMesh(const VtkTetMesh&) = delete;
  VtkTetMesh& operator=(const VtkTetMesh&) = delete;

  /// Points (shared with VTK when float/double AOS, else copied to double),
  /// int64 tets, and the selected fields.
  const TetMeshView& view() const { return view_; }
  const ConversionReport& report() const { return report_; }
  /// Per output tet, the source cell it came from: its cell id in its grid
  /// plus the cell counts of the grids with 3D cells before it in traversal order.
  const std::vector<std::int64_t>& sourceCells() const { return sourceCell_; }
  /// An owning double-precision copy.
  TetMesh toTetMesh() const;

 private:
  friend class MeshBuilder;
  vtkSmartPointer<vtkDataObject> source_;
  std::vector<double> ownedXyz_;
  std::vector<std::int64_t> tets_;
  std::vector<std::int64_t> sourceCell_;
  std::vector<std::vector<double>> ownedFields_;
  TetMeshView view_;
  ConversionReport report_;
};

/// A requested array that is not there, or a selector that does not fit it.
/// The message lists the arrays present.
class UnknownFieldError : public InvalidArgumentError {
 public:
  using InvalidArgumentError::InvalidArgumentError;
};

/// Converts a vtkUnstructuredGrid, or a composite (multiblock, partitioned)
/// of them: points of the blocks are concatenated (no merging across blocks),
/// a field must exist in every block that has 3D cells. Throws
/// InvalidArgumentError for a null object or another data type (the message
/// names it), InvalidMeshError when there are no 3D cells (the counts of the
/// ignored lower-dimensional cells are in the message) or a coordinate is not
/// finite, UnknownFieldError for a missing array.
VtkTetMesh fromVtk(vtkDataObject* data, const ConvertOptions& options = {});

/// One point or cell array, as --info lists it.
struct ArrayInfo {
  std::string name;
  bool cellData = false;
  int components = 1;
  std::string valueType;  // VTK's name: "float", "double", "int", ...
  /// Per component, then (for more than one component) the magnitude.
  std::vector<std::pair<double, double>> ranges;
};

/// Numeric arrays present in every block that has 3D cells: point arrays
/// first, each group in VTK's order. Ranges span all those blocks.
std::vector<ArrayInfo> listArrays(vtkDataObject* data);

/// VTK's class name of a cell type without "vtk": "Hexahedron", "QuadraticTetra".
std::string cellTypeName(int vtkCellType);

}  // namespace pbvr::vtk
