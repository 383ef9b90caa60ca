#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
#include <cub/device/device_reduce.cuh>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "allocation_failure.hpp"
#include "core/tet_volume.hpp"
#include "cuda/cuda_check.hpp"
#include "cuda/device_buffer.hpp"
#include "device_scene.hpp"
#include "mesh_analysis.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

constexpr int kBlock = 256;
constexpr unsigned long long kNone = ~0ull;

unsigned blocksFor(std::int64_t n) {
  return static_cast<unsigned>((n + kBlock - 1) / kBlock);
}

/// A strided float or double array in GPU memory, read as double.
struct DeviceValues {
  const unsigned char* data;
  std::int64_t stride;
  bool isDouble;
  __device__ double at(std::int64_t i) const {
    const unsigned char* p = data + i * stride;
    return isDouble ? *reinterpret_cast<const double*>(p)
                    : static_cast<double>(*reinterpret_cast<const float*>(p));
  }
};

DeviceValues valuesOf(const ArrayView& array) {
  const std::int64_t size = array.type == ValueType::Float64 ? 8 : 4;
  return {static_cast<const unsigned char*>(array.data),
          array.strideBytes != 0 ? array.strideBytes : size, array.type == ValueType::Float64};
}

bool readableInPlace(const ArrayView& array) {
  return array.type == ValueType::Float32 &&
         (array.strideBytes == 0 || array.strideBytes == sizeof(float)) &&
         reinterpret_cast<std::uintptr_t>(array.data) % alignof(float) == 0;
}

// The renderer works in float: as the host's fitsFloat.
__device__ bool fitsFloat(double v) {
  return isfinite(v) && fabs(v) <= 3.4028234663852886e38;
}

/// A float as an unsigned key of the same order (for atomicMin/Max).
__device__ unsigned long long orderedKey(float f) {
  const unsigned u = __float_as_uint(f);
  return (u & 0x80000000u) != 0 ? ~u : (u | 0x80000000u);
}
float fromOrderedKey(unsigned long long key) {
  const auto k = static_cast<unsigned>(key);
  const unsigned u = (k & 0x80000000u) != 0 ? (k & 0x7fffffffu) : ~k;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

/// values - shift -> float (out may be null: check only) and the floats' range, in
/// one pass: words[0] gets the first point that does not fit float, words[1]
/// the smallest value's orderedKey, words[2] the complement of the largest's
/// (all three start at ~0, one memset). A warp reduces before its atomics.
__global__ void floatsKernel(DeviceValues in, std::int64_t n, double shift, float* out,
                             unsigned long long* words) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  unsigned long long lo = kNone, notHi = kNone;
  if (i < n) {
    const double v = in.at(i) - shift;
    if (!fitsFloat(v)) atomicMin(&words[0], static_cast<unsigned long long>(i));
    const float f = static_cast<float>(v);
    if (out != nullptr) out[i] = f;
    lo = orderedKey(f);
    notHi = ~lo;
  }
  for (int offset = 16; offset > 0; offset /= 2) {  // every lane is here: full warps
    lo = min(lo, __shfl_down_sync(0xffffffffu, lo, offset));
    notHi = min(notHi, __shfl_down_sync(0xffffffffu, notHi, offset));
  }
  if ((threadIdx.x & 31) == 0 && lo != kNone) {
    atomicMin(&words[1], lo);
    atomicMin(&words[2], notHi);
  }
}

/// Indices in range (else the first bad cell to *firstBad); int64 -> int32
/// into `out` when it is not null.
__global__ void tetsKernel(const void* in, bool is64, std::int64_t cells, std::int64_t points,
                           std::int32_t* out, unsigned long long* firstBad) {
  const std::int64_t c = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (c >= cells) return;
  for (int k = 0; k < 4; ++k) {
    const std::int64_t v = is64 ? static_cast<const std::int64_t*>(in)[4 * c + k]
                                : static_cast<const std::int32_t*>(in)[4 * c + k];
    if (v < 0 || v >= points) atomicMin(firstBad, static_cast<unsigned long long>(c));
    if (out != nullptr) out[4 * c + k] = static_cast<std::int32_t>(v);
  }
}

/// |V| per cell in double from the caller's coordinates, 0 for degenerate
/// cells (core/tet_volume.hpp, as the host's analyzeMesh). counts[0]: degenerate, counts[1]:
/// negative.
__global__ void volumeKernel(DeviceValues x, DeviceValues y, DeviceValues z,
                             const std::int32_t* tets, std::int64_t cells, double* volume,
                             unsigned long long* counts) {
  const std::int64_t c = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (c >= cells) return;
  std::int64_t v[4];
  double p[4][3];
  for (int k = 0; k < 4; ++k) {
    v[k] = tets[4 * c + k];
    p[k][0] = x.at(v[k]);
    p[k][1] = y.at(v[k]);
    p[k][2] = z.at(v[k]);
  }
  const TetVolume tet = tetVolume(p, v);
  if (tet.degenerate) {
    atomicAdd(&counts[0], 1ull);
    volume[c] = 0.0;
    return;
  }
  const double signedVolume = tet.signedVolume;
  if (signedVolume < 0.0) atomicAdd(&counts[1], 1ull);
  volume[c] = fabs(signedVolume);
}

struct Box {
  double lo[3], hi[3];
};

struct PointBox {
  DeviceValues x, y, z;
  __device__ Box operator()(std::int64_t i) const {
    const double c[3] = {x.at(i), y.at(i), z.at(i)};
    return {{c[0], c[1], c[2]}, {c[0], c[1], c[2]}};
  }
};

struct MergeBoxes {
  __device__ Box operator()(const Box& a, const Box& b) const {
    Box m;
    for (int k = 0; k < 3; ++k) {
      m.lo[k] = fmin(a.lo[k], b.lo[k]);
      m.hi[k] = fmax(a.hi[k], b.hi[k]);
    }
    return m;
  }
};

struct Range {
  float lo, hi;
};

// The Scene's own GPU memory (converted arrays, volumes).
struct MeshStorage {
  DeviceBuffer<float> x, y, z;
  DeviceBuffer<std::int32_t> tets;
  DeviceBuffer<double> volume;
};
struct FieldStorage {
  DeviceBuffer<float> values;
};

/// A few scalars of results, in GPU memory and then on the host.
template <typename T>
T download(const T* device) {
  T host{};
  PBVR_CUDA_CHECK(cudaMemcpy(&host, device, sizeof(T), cudaMemcpyDeviceToHost));
  return host;
}

template <typename T, typename Iterator, typename Op>
T reduce(Iterator begin, std::int64_t n, Op op, T init) {
  DeviceBuffer<T> result;
  result.reserve(1);
  std::size_t bytes = 0;
  PBVR_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, bytes, begin, result.data(), n, op, init));
  DeviceBuffer<unsigned char> temp;
  temp.reserve(bytes);
  PBVR_CUDA_CHECK(cub::DeviceReduce::Reduce(temp.data(), bytes, begin, result.data(), n, op, init));
  return download(result.data());
}

double sum(const double* values, std::int64_t n) {
  DeviceBuffer<double> result;
  result.reserve(1);
  std::size_t bytes = 0;
  PBVR_CUDA_CHECK(cub::DeviceReduce::Sum(nullptr, bytes, values, result.data(), n));
  DeviceBuffer<unsigned char> temp;
  temp.reserve(bytes);
  PBVR_CUDA_CHECK(cub::DeviceReduce::Sum(temp.data(), bytes, values, result.data(), n));
  return download(result.data());
}

std::atomic<std::uint64_t> nextDeviceId{1ull << 62};  // apart from the host Scenes' ids

/// `values` - `shift` as float in GPU memory: in place (no shift, a float
/// layout the kernels read) or into `storage`; throws for a value that does
/// not fit float. Returns the bytes converted; `range` (when not null) gets
/// the floats' smallest and largest. `words`: 3 of scratch, words[0] the
/// first bad point after a throw.
std::int64_t deviceFloats(const ArrayView& values, const std::string& what,
                          DeviceBuffer<float>& storage, const float*& out,
                          unsigned long long* words, bool copy = false, Range* range = nullptr,
                          double shift = 0.0) {
  if (shift != 0.0) copy = true;
  const std::int64_t n = values.count;
  PBVR_CUDA_CHECK(cudaMemset(words, 0xff, 3 * sizeof(unsigned long long)));
  std::int64_t converted = 0;
  float* target = nullptr;
  if (readableInPlace(values) && !copy) {
    out = static_cast<const float*>(values.data);
  } else {
    storage.reserve(static_cast<std::size_t>(n));
    target = storage.data();
    out = target;
    converted = n * static_cast<std::int64_t>(sizeof(float));
  }
  floatsKernel<<<blocksFor(n), kBlock>>>(valuesOf(values), n, shift, target, words);
  PBVR_CUDA_CHECK(cudaGetLastError());
  unsigned long long result[3];
  PBVR_CUDA_CHECK(cudaMemcpy(result, words, sizeof result, cudaMemcpyDeviceToHost));
  if (result[0] != kNone)
    throw InvalidMeshError(what + " is not finite in float at point " + std::to_string(result[0]));
  if (range != nullptr) *range = {fromOrderedKey(result[1]), fromOrderedKey(~result[2])};
  return converted;
}

}  // namespace

Scene DeviceSceneBuilder::mesh(const PointsView& points, const TetsView& tets) {
  const std::int64_t n = points.count(), cells = tets.cellCount;
  if (n <= 0) throw InvalidMeshError("the mesh has no points");
  if (cells <= 0) throw InvalidMeshError("the mesh has no cells");
  if (n > std::numeric_limits<std::int32_t>::max() ||
      cells > std::numeric_limits<std::int32_t>::max())
    throw InvalidArgumentError(
        "meshes with more than 2^31 - 1 points or cells are not supported (the kernels index "
        "points with int32)");
  checkArray(points.x, "x coordinates", n);
  checkArray(points.y, "y coordinates", n);
  checkArray(points.z, "z coordinates", n);
  if (tets.type != ValueType::Int32 && tets.type != ValueType::Int64)
    throw InvalidMeshError("tet indices must be int32 or int64");
  if (tets.data == nullptr) throw InvalidMeshError("tet indices: null pointer");

  auto storage = std::make_shared<MeshStorage>();
  DeviceBuffer<unsigned long long> scratch;  // first bad item; two counters
  scratch.reserve(3);
  Scene scene;
  auto mesh = std::make_shared<Scene::Mesh>();
  mesh->pointCount = n;
  mesh->cellCount = cells;
  mesh->onDevice = true;
  std::int64_t converted = 0;
  // The bounds from the solver's own values (in double), before conversion:
  // a mesh far from the origin against its size is converted relative to
  // its centre, as a host Scene is (Scene::origin()), so that doubles at 1e7
  // or 1e15 keep their shape in float.
  const double inf = std::numeric_limits<double>::infinity();
  const Box box = reduce(thrust::make_transform_iterator(
                             thrust::counting_iterator<std::int64_t>(0),
                             PointBox{valuesOf(points.x), valuesOf(points.y), valuesOf(points.z)}),
                         n, MergeBoxes{}, Box{{inf, inf, inf}, {-inf, -inf, -inf}});
  mesh->bounds = {{box.lo[0], box.lo[1], box.lo[2]}, {box.hi[0], box.hi[1], box.hi[2]}};
  mesh->origin = floatOrigin(mesh->bounds);
  const float* axes[3] = {};
  const ArrayView* views[3] = {&points.x, &points.y, &points.z};
  DeviceBuffer<float>* owned[3] = {&storage->x, &storage->y, &storage->z};
  for (int k = 0; k < 3; ++k) {
    try {
      converted += deviceFloats(*views[k], "x", *owned[k], axes[k], scratch.data(), false, nullptr,
                                mesh->origin[k]);
    } catch (const InvalidMeshError&) {
      const unsigned long long bad = download(scratch.data());
      throw InvalidMeshError("point " + std::to_string(bad) +
                             " has a coordinate that is not finite in float");
    }
  }
  mesh->px = {axes[0], static_cast<std::size_t>(n)};
  mesh->py = {axes[1], static_cast<std::size_t>(n)};
  mesh->pz = {axes[2], static_cast<std::size_t>(n)};

  const bool is64 = tets.type == ValueType::Int64;
  std::int32_t* convertedTets = nullptr;
  if (is64) {
    storage->tets.reserve(static_cast<std::size_t>(4 * cells));
    convertedTets = storage->tets.data();
    converted += 16 * cells;
  }
  PBVR_CUDA_CHECK(cudaMemset(scratch.data(), 0xff, sizeof(unsigned long long)));
  tetsKernel<<<blocksFor(cells), kBlock>>>(tets.data, is64, cells, n, convertedTets,
                                           scratch.data());
  PBVR_CUDA_CHECK(cudaGetLastError());
  if (const unsigned long long bad = download(scratch.data()); bad != kNone)
    throw InvalidMeshError("tet " + std::to_string(bad) + " refers to a point outside the mesh's " +
                           std::to_string(n) + " points");
  const std::int32_t* index = is64 ? convertedTets : static_cast<const std::int32_t*>(tets.data);
  mesh->tets = {index, static_cast<std::size_t>(4 * cells)};

  storage->volume.reserve(static_cast<std::size_t>(cells));
  PBVR_CUDA_CHECK(cudaMemset(scratch.data() + 1, 0, 2 * sizeof(unsigned long long)));
  volumeKernel<<<blocksFor(cells), kBlock>>>(valuesOf(points.x), valuesOf(points.y),
                                             valuesOf(points.z), index, cells,
                                             storage->volume.data(), scratch.data() + 1);
  PBVR_CUDA_CHECK(cudaGetLastError());
  mesh->check.cells = cells;
  mesh->check.degenerateCells = static_cast<std::int64_t>(download(scratch.data() + 1));
  mesh->check.negativeCells = static_cast<std::int64_t>(download(scratch.data() + 2));
  mesh->totalVolume = sum(storage->volume.data(), cells);
  if (!(mesh->totalVolume > 0.0)) throw InvalidMeshError("every cell of the mesh is degenerate");
  mesh->deviceVolume = storage->volume.data();

  mesh->id = nextDeviceId.fetch_add(1);
  mesh->deviceStorage = storage;
  scene.mesh_ = std::move(mesh);
  scene.field_ = std::make_shared<Scene::Field>();
  scene.bytesConverted_ = converted;
  scene.id_ = nextDeviceId.fetch_add(1);
  return scene;
}

Scene DeviceSceneBuilder::withField(const Scene& mesh, const FieldView& field, bool copy) {
  if (!mesh.onDevice()) throw InvalidArgumentError("withField needs a device scene");
  checkArray(field.values, "field '" + field.name + "'", mesh.pointCount());
  auto storage = std::make_shared<FieldStorage>();
  DeviceBuffer<unsigned long long> scratch;
  scratch.reserve(3);
  const float* values = nullptr;
  Scene scene;
  scene.mesh_ = mesh.mesh_;
  // Validation, conversion and range in one pass and one download.
  Range range{};
  scene.bytesConverted_ = deviceFloats(field.values, "field '" + field.name + "'", storage->values,
                                       values, scratch.data(), copy, &range);
  auto built = std::make_shared<Scene::Field>();
  built->name = field.name;
  built->values = {values, static_cast<std::size_t>(mesh.pointCount())};
  built->min = range.lo;
  built->max = range.hi;
  built->deviceStorage = storage;
  scene.field_ = std::move(built);
  scene.id_ = nextDeviceId.fetch_add(1);
  return scene;
}

}  // namespace pbvr::detail
