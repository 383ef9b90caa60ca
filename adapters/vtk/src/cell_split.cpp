#include "cell_split.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <span>

#include <vtkCellType.h>

namespace pbvr::vtk::detail {
namespace {

// A face as a local vertex cycle in VTK's order (outward by the right-hand rule
// for a positively oriented cell).
struct Face {
  int size;
  std::array<int, 6> vertices;
};

constexpr Face kPyramidFaces[] = {
    {4, {0, 3, 2, 1}}, {3, {0, 1, 4}}, {3, {1, 2, 4}}, {3, {2, 3, 4}}, {3, {3, 0, 4}}};
constexpr Face kWedgeFaces[] = {
    {3, {0, 1, 2}}, {3, {3, 5, 4}}, {4, {0, 3, 4, 1}}, {4, {1, 4, 5, 2}}, {4, {2, 5, 3, 0}}};
constexpr Face kHexahedronFaces[] = {{4, {0, 4, 7, 3}}, {4, {1, 2, 6, 5}}, {4, {0, 1, 5, 4}},
                                     {4, {3, 7, 6, 2}}, {4, {0, 3, 2, 1}}, {4, {4, 5, 6, 7}}};
constexpr Face kPentagonalPrismFaces[] = {
    {5, {0, 4, 3, 2, 1}}, {5, {5, 6, 7, 8, 9}}, {4, {0, 1, 6, 5}}, {4, {1, 2, 7, 6}},
    {4, {2, 3, 8, 7}},    {4, {3, 4, 9, 8}},    {4, {4, 0, 5, 9}}};
constexpr Face kHexagonalPrismFaces[] = {
    {6, {0, 5, 4, 3, 2, 1}}, {6, {6, 7, 8, 9, 10, 11}}, {4, {0, 1, 7, 6}},   {4, {1, 2, 8, 7}},
    {4, {2, 3, 9, 8}},       {4, {3, 4, 10, 9}},        {4, {4, 5, 11, 10}}, {4, {5, 0, 6, 11}}};
// A voxel's points run x fastest; this lists them in hexahedron order.
constexpr std::array<int, 8> kVoxelToHexahedron = {0, 1, 3, 2, 4, 5, 7, 6};

constexpr int kMaxCorners = 12;
constexpr int kMaxFaceSize = 6;

std::span<const Face> facesOf(Shape shape) {
  switch (shape) {
    case Shape::Pyramid:
      return kPyramidFaces;
    case Shape::Wedge:
      return kWedgeFaces;
    case Shape::Hexahedron:
    case Shape::Voxel:
      return kHexahedronFaces;
    case Shape::PentagonalPrism:
      return kPentagonalPrismFaces;
    case Shape::HexagonalPrism:
      return kHexagonalPrismFaces;
    default:
      return {};
  }
}

}  // namespace

Shape shapeOf(int vtkCellType) {
  switch (vtkCellType) {
    case VTK_TETRA:
    case VTK_QUADRATIC_TETRA:
    case VTK_LAGRANGE_TETRAHEDRON:
    case VTK_BEZIER_TETRAHEDRON:
      return Shape::Tetra;
    case VTK_PYRAMID:
    case VTK_QUADRATIC_PYRAMID:
    case VTK_TRIQUADRATIC_PYRAMID:
    case VTK_LAGRANGE_PYRAMID:
    case VTK_BEZIER_PYRAMID:
      return Shape::Pyramid;
    case VTK_WEDGE:
    case VTK_QUADRATIC_WEDGE:
    case VTK_QUADRATIC_LINEAR_WEDGE:
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE:
    case VTK_LAGRANGE_WEDGE:
    case VTK_BEZIER_WEDGE:
      return Shape::Wedge;
    case VTK_HEXAHEDRON:
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_TRIQUADRATIC_HEXAHEDRON:
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
    case VTK_BEZIER_HEXAHEDRON:
      return Shape::Hexahedron;
    case VTK_VOXEL:
      return Shape::Voxel;
    case VTK_PENTAGONAL_PRISM:
      return Shape::PentagonalPrism;
    case VTK_HEXAGONAL_PRISM:
      return Shape::HexagonalPrism;
    case VTK_POLYHEDRON:
      return Shape::Polyhedron;
    default:
      return Shape::None;
  }
}

int cornerCount(Shape shape) {
  switch (shape) {
    case Shape::Tetra:
      return 4;
    case Shape::Pyramid:
      return 5;
    case Shape::Wedge:
      return 6;
    case Shape::Hexahedron:
    case Shape::Voxel:
      return 8;
    case Shape::PentagonalPrism:
      return 10;
    case Shape::HexagonalPrism:
      return 12;
    default:
      return 0;
  }
}

int tetsPerCell(Shape shape) {
  switch (shape) {
    case Shape::Tetra:
      return 1;
    case Shape::Pyramid:
      return 2;
    case Shape::Wedge:
      return 3;
    case Shape::Hexahedron:
    case Shape::Voxel:
      return 6;
    case Shape::PentagonalPrism:
      return 9;
    case Shape::HexagonalPrism:
      return 12;
    default:
      return 0;
  }
}

int CellSplitter::split(Shape shape, const vtkIdType* ids, std::int64_t offset) {
  const int corners = cornerCount(shape);
  std::array<std::int64_t, kMaxCorners> global{};
  for (int i = 0; i < corners; ++i) {
    const int local = shape == Shape::Voxel ? kVoxelToHexahedron[i] : i;
    global[i] = static_cast<std::int64_t>(ids[local]) + offset;
  }
  if (shape == Shape::Tetra) {
    for (int i = 0; i < 4; ++i) tets_.push_back(global[i]);
    return 1;
  }
  const std::int64_t apex = *std::min_element(global.begin(), global.begin() + corners);
  int added = 0;
  std::array<std::int64_t, kMaxFaceSize> face{};
  for (const Face& local : facesOf(shape)) {
    for (int i = 0; i < local.size; ++i) face[i] = global[local.vertices[i]];
    added += coneOverFace(face.data(), local.size, apex);
  }
  return added;
}

int CellSplitter::splitPolyhedron(const vtkIdType* faceStream, vtkIdType faceCount,
                                  std::int64_t offset) {
  std::int64_t apex = std::numeric_limits<std::int64_t>::max();
  const vtkIdType* cursor = faceStream;
  for (vtkIdType f = 0; f < faceCount; ++f) {
    const vtkIdType size = *cursor++;
    for (vtkIdType i = 0; i < size; ++i)
      apex = std::min(apex, static_cast<std::int64_t>(*cursor++) + offset);
  }
  int added = 0;
  cursor = faceStream;
  for (vtkIdType f = 0; f < faceCount; ++f) {
    const vtkIdType size = *cursor++;
    face_.clear();
    for (vtkIdType i = 0; i < size; ++i)
      face_.push_back(static_cast<std::int64_t>(*cursor++) + offset);
    added += coneOverFace(face_.data(), static_cast<int>(size), apex);
  }
  return added;
}

int CellSplitter::coneOverFace(const std::int64_t* face, int size, std::int64_t apex) {
  // A face through the apex lies in the cone's boundary: it yields no tet.
  if (std::find(face, face + size, apex) != face + size) return 0;
  const int start = static_cast<int>(std::min_element(face, face + size) - face);
  int added = 0;
  for (int i = 1; i + 1 < size; ++i) {
    const std::int64_t a = face[start];
    const std::int64_t b = face[(start + i) % size];
    const std::int64_t c = face[(start + i + 1) % size];
    if (a == b || b == c || a == c) {
      ++collapsed_;
      continue;
    }
    // (a, c, b, apex): positive when the face is outward, as VTK lists it.
    tets_.push_back(a);
    tets_.push_back(c);
    tets_.push_back(b);
    tets_.push_back(apex);
    ++added;
  }
  return added;
}

}  // namespace pbvr::vtk::detail
