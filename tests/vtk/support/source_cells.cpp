#include "support/source_cells.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellSizeFilter.h>
#include <vtkCellType.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

namespace pbvr::test {
namespace {

using Vec = std::array<double, 3>;

Vec sub(const Vec& a, const Vec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

std::vector<vtkUnstructuredGrid*> gridsOf(vtkDataObject* data) {
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) return {grid};
  std::vector<vtkUnstructuredGrid*> grids;
  auto* composite = vtkCompositeDataSet::SafeDownCast(data);
  auto it = vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    if (auto* grid = vtkUnstructuredGrid::SafeDownCast(it->GetCurrentDataObject()))
      grids.push_back(grid);
  return grids;
}

// The cell types the adapter splits, and into how many tets (README.md).
int documentedTets(int type) {
  switch (type) {
    case VTK_TETRA:
    case VTK_QUADRATIC_TETRA:
      return 1;
    case VTK_PYRAMID:
    case VTK_QUADRATIC_PYRAMID:
      return 2;
    case VTK_WEDGE:
    case VTK_QUADRATIC_WEDGE:
      return 3;
    case VTK_HEXAHEDRON:
    case VTK_VOXEL:
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_TRIQUADRATIC_HEXAHEDRON:
      return 6;
    case VTK_PENTAGONAL_PRISM:
      return 9;
    case VTK_HEXAGONAL_PRISM:
      return 12;
    case VTK_POLYHEDRON:
      return -1;  // depends on its faces
    default:
      return 0;
  }
}

// Points of a cell that are corners: all of a linear cell; a quadratic cell
// lists its corners first, as many as its linear shape has (by its edges).
int cornersOf(vtkCell* cell) {
  if (cell->IsLinear()) return cell->GetNumberOfPoints();
  switch (cell->GetNumberOfEdges()) {
    case 6:
      return 4;  // tetra
    case 8:
      return 5;  // pyramid
    case 9:
      return 6;  // wedge
    default:
      return 8;  // hexahedron
  }
}

// A face's corner ids in order (a quadratic face lists its corners first).
std::vector<vtkIdType> corners(vtkCell* face) {
  const int count = face->IsLinear() ? face->GetNumberOfPoints() : face->GetNumberOfEdges();
  std::vector<vtkIdType> ids(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) ids[i] = face->GetPointId(i);
  return ids;
}

std::size_t distinctCount(std::vector<vtkIdType> ids) {
  std::sort(ids.begin(), ids.end());
  return static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
}

bool planarFace(vtkPoints* points, const std::vector<vtkIdType>& face) {
  if (distinctCount(face) <= 3) return true;
  std::vector<Vec> p(face.size());
  Vec centre{0, 0, 0};
  for (std::size_t i = 0; i < face.size(); ++i) {
    points->GetPoint(face[i], p[i].data());
    for (int k = 0; k < 3; ++k) centre[k] += p[i][k] / static_cast<double>(face.size());
  }
  Vec normal{0, 0, 0};  // Newell's normal
  double size = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec n = cross(sub(p[i], centre), sub(p[(i + 1) % p.size()], centre));
    for (int k = 0; k < 3; ++k) normal[k] += n[k];
    size = std::max(size, std::sqrt(dot(sub(p[i], centre), sub(p[i], centre))));
  }
  const double length = std::sqrt(dot(normal, normal));
  if (length == 0.0) return true;
  for (const Vec& q : p)
    if (std::abs(dot(sub(q, centre), normal)) / length > 1e-12 * size) return false;
  return true;
}

}  // namespace

SourceFacts analyzeSource(vtkDataObject* data) {
  SourceFacts facts;
  std::map<std::vector<vtkIdType>, std::pair<int, std::size_t>> faces;  // key -> (cells, corners)
  vtkNew<vtkGenericCell> cell;
  for (vtkUnstructuredGrid* grid : gridsOf(data)) {
    bool has3D = false;
    for (vtkIdType c = 0; c < grid->GetNumberOfCells() && !has3D; ++c)
      has3D = documentedTets(grid->GetCellType(c)) != 0;
    if (!has3D) continue;
    vtkNew<vtkCellSizeFilter> sizes;
    sizes->SetInputData(grid);
    sizes->Update();
    vtkDataArray* vtkVolumes =
        vtkDataSet::SafeDownCast(sizes->GetOutput())->GetCellData()->GetArray("Volume");
    vtkPoints* points = grid->GetPoints();
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
      const int documented = documentedTets(grid->GetCellType(c));
      if (documented == 0) continue;
      ++facts.cells3D;
      grid->GetCell(c, cell);
      const int cornerCount = cornersOf(cell);
      std::vector<vtkIdType> cellCorners;
      for (int i = 0; i < cornerCount; ++i) cellCorners.push_back(cell->GetPointId(i));
      const vtkIdType apex = *std::min_element(cellCorners.begin(), cellCorners.end());
      const bool distinct = distinctCount(cellCorners) == cellCorners.size();

      double bounded = 0.0;
      bool planar = true;
      std::int64_t fromFaces = 0;
      Vec origin;
      points->GetPoint(cellCorners.front(), origin.data());
      std::set<std::vector<vtkIdType>> cellFaces;
      for (int f = 0; f < cell->GetNumberOfFaces(); ++f) {
        const std::vector<vtkIdType> face = corners(cell->GetFace(f));
        const std::size_t unique = distinctCount(face);
        if (unique < 3) continue;
        planar = planar && planarFace(points, face);
        if (std::find(face.begin(), face.end(), apex) == face.end())
          fromFaces += static_cast<std::int64_t>(unique) - 2;
        // The fan from the face's smallest id, as a signed volume about `origin`.
        const std::size_t start =
            static_cast<std::size_t>(std::min_element(face.begin(), face.end()) - face.begin());
        for (std::size_t i = 1; i + 1 < face.size(); ++i) {
          Vec p[3];
          points->GetPoint(face[start], p[0].data());
          points->GetPoint(face[(start + i) % face.size()], p[1].data());
          points->GetPoint(face[(start + i + 1) % face.size()], p[2].data());
          bounded += dot(sub(p[0], origin), cross(sub(p[1], origin), sub(p[2], origin))) / 6.0;
        }
        std::vector<vtkIdType> key = face;
        std::sort(key.begin(), key.end());
        key.erase(std::unique(key.begin(), key.end()), key.end());
        if (cellFaces.insert(key).second) {
          auto& entry = faces[key];
          ++entry.first;
          entry.second = unique;
        }
      }
      const bool tetra = documented == 1;
      facts.expectedTets += tetra ? 1 : (distinct && documented > 0 ? documented : fromFaces);
      facts.boundedVolume.push_back(std::abs(bounded));
      facts.vtkVolume.push_back(std::abs(vtkVolumes->GetTuple1(c)));
      facts.planar.push_back(planar && cell->IsLinear());
      double bounds[6];
      cell->GetBounds(bounds);
      const double diagonal =
          std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
      facts.scale.push_back(diagonal * diagonal * diagonal);
    }
  }
  for (const auto& [key, entry] : faces)
    if (entry.first == 1) facts.boundaryTriangles += static_cast<std::int64_t>(entry.second) - 2;
  return facts;
}

TriangleSharing triangleSharing(const TetMeshView& mesh) {
  std::map<std::array<std::int64_t, 3>, int> shared;
  for (std::int64_t t = 0; t < mesh.tets.cellCount; ++t) {
    std::array<std::int64_t, 4> v;
    for (int k = 0; k < 4; ++k) v[k] = mesh.tets.index(t, k);
    std::set<std::array<std::int64_t, 3>> own;
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::int64_t, 3> tri;
      int n = 0;
      for (int k = 0; k < 4; ++k)
        if (k != skip) tri[n++] = v[k];
      std::sort(tri.begin(), tri.end());
      if (tri[0] == tri[1] || tri[1] == tri[2]) continue;
      own.insert(tri);
    }
    for (const auto& tri : own) ++shared[tri];
  }
  TriangleSharing sharing;
  for (const auto& [tri, count] : shared) {
    if (count == 1)
      ++sharing.boundary;
    else if (count == 2)
      ++sharing.interior;
    else
      ++sharing.overShared;
  }
  return sharing;
}

double signedTetVolume(const TetMeshView& mesh, std::int64_t tet) {
  Vec p[4];
  for (int k = 0; k < 4; ++k) {
    const std::int64_t v = mesh.tets.index(tet, k);
    p[k] = {mesh.points.x.at(v), mesh.points.y.at(v), mesh.points.z.at(v)};
  }
  return dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0]))) / 6.0;
}

}  // namespace pbvr::test
