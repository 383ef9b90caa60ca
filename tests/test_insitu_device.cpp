// The in-situ context with a solver's arrays in GPU memory (CUDA builds;
// the tests skip without a device): read in place, nothing uploaded per
// frame, layouts converted on the device, updates and errors.
#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/insitu.hpp"
#include "pbvr/renderer.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

bool identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgba)) == 0;
}

// A device copy of a host vector, freed at scope exit.
template <typename T>
struct DeviceArray {
  T* data = nullptr;
  std::size_t count = 0;
  explicit DeviceArray(const std::vector<T>& host) : count(host.size()) {
    EXPECT_EQ(cudaMalloc(&data, count * sizeof(T)), cudaSuccess);
    write(host);
  }
  void write(const std::vector<T>& host) {
    EXPECT_EQ(cudaMemcpy(data, host.data(), count * sizeof(T), cudaMemcpyHostToDevice),
              cudaSuccess);
  }
  ~DeviceArray() { cudaFree(data); }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
};

struct HostArrays {
  std::vector<float> x, y, z, field, xyz;
  std::vector<double> xd, yd, zd, fieldd;
  std::vector<std::int32_t> tets;
  std::vector<std::int64_t> tets64;
  HostArrays() {
    const TetMesh& mesh = test::spxMesh();
    for (std::int64_t p = 0; p < mesh.pointCount(); ++p) {
      for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(mesh.xyz[3 * p + k]));
      x.push_back(xyz[3 * p]);
      y.push_back(xyz[3 * p + 1]);
      z.push_back(xyz[3 * p + 2]);
      field.push_back(static_cast<float>(mesh.fields[0].values[p]));
    }
    xd.assign(x.begin(), x.end());
    yd.assign(y.begin(), y.end());
    zd.assign(z.begin(), z.end());
    fieldd.assign(field.begin(), field.end());
    tets.assign(mesh.tets.begin(), mesh.tets.end());
    tets64.assign(mesh.tets.begin(), mesh.tets.end());
  }
  std::int64_t points() const { return static_cast<std::int64_t>(x.size()); }
  std::int64_t cells() const { return static_cast<std::int64_t>(tets.size() / 4); }
};

// The packed float32/int32 arrays of HostArrays in GPU memory.
struct DeviceMesh {
  DeviceArray<float> x, y, z, field;
  DeviceArray<std::int32_t> tets;
  std::int64_t points, cells;
  explicit DeviceMesh(const HostArrays& host)
      : x(host.x),
        y(host.y),
        z(host.z),
        field(host.field),
        tets(host.tets),
        points(host.points()),
        cells(host.cells()) {}
  void share(InSituContext& context) const {
    context.shareMesh(PointsView::separate(x.data, y.data, z.data, points),
                      TetsView::of(tets.data, cells));
    context.shareField("density", ArrayView::of(field.data, points));
  }
};

class InSituDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!cudaAvailable()) GTEST_SKIP() << "no CUDA device on this machine";
  }
  static RenderSettings settings() {
    RenderSettings s;
    s.width = 96;
    s.height = 72;
    s.particleBudget = 300'000;
    return s;
  }
  static std::unique_ptr<InSituContext> context() {
    auto c = std::make_unique<InSituContext>(InSituOptions{.backend = BackendKind::Cuda});
    c->setSettings(settings());
    return c;
  }
};

TEST_F(InSituDevice, PackedArraysAreReadInPlaceAndFramesUploadNothing) {
  const HostArrays host;
  DeviceMesh device(host);
  auto gpu = context();
  device.share(*gpu);
  gpu->render();
  EXPECT_EQ(gpu->stats().bytesConverted, 0u);
  // The first frame uploads the TF table only; the next ones nothing at all.
  EXPECT_LE(gpu->stats().bytesUploaded, 65536u * sizeof(Rgba));
  for (int frame = 0; frame < 3; ++frame) {
    gpu->render();
    EXPECT_EQ(gpu->stats().bytesUploaded, 0u);
    EXPECT_GT(gpu->stats().particlesProjected, 0u);
  }
  // Close to the host arrays' image (the total volume is summed in another
  // order on the device, which may move a few particles).
  InSituContext cpu({.backend = BackendKind::Cuda});
  cpu.setSettings(settings());
  cpu.shareMesh(PointsView::separate(host.x.data(), host.y.data(), host.z.data(), host.points()),
                TetsView::of(host.tets.data(), host.cells()));
  cpu.shareField("density", ArrayView::of(host.field.data(), host.points()));
  const Image& a = gpu->render();
  const Image& b = cpu.render();
  double difference = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    difference += std::abs(a.pixels[i].r - b.pixels[i].r) + std::abs(a.pixels[i].a - b.pixels[i].a);
  EXPECT_LT(difference / static_cast<double>(a.pixels.size()), 1e-3);
}

TEST_F(InSituDevice, OtherLayoutsAreConvertedOnTheDeviceAndGiveTheSameImage) {
  const HostArrays host;
  DeviceMesh device(host);
  auto packed = context();
  device.share(*packed);
  const Image expected = packed->render();

  DeviceArray xd(host.xd), yd(host.yd), zd(host.zd), fieldd(host.fieldd);
  DeviceArray tets64(host.tets64);
  auto doubles = context();
  doubles->shareMesh(PointsView::separate(xd.data, yd.data, zd.data, host.points()),
                     TetsView::of(tets64.data, host.cells()));
  doubles->shareField("density", ArrayView::of(fieldd.data, host.points()));
  EXPECT_TRUE(identical(doubles->render(), expected));
  EXPECT_EQ(doubles->stats().bytesConverted,
            static_cast<std::uint64_t>(16 * host.points() + 16 * host.cells()));

  DeviceArray xyz(host.xyz);
  auto interleaved = context();
  interleaved->shareMesh(PointsView::interleaved(xyz.data, host.points()),
                         TetsView::of(device.tets.data, host.cells()));
  interleaved->shareField("density", ArrayView::of(device.field.data, host.points()));
  EXPECT_TRUE(identical(interleaved->render(), expected));
  EXPECT_EQ(interleaved->stats().bytesConverted, static_cast<std::uint64_t>(12 * host.points()));
}

// Doubles far from the origin (issue 21's 1e7 and 1e15) in GPU memory are
// converted relative to the mesh's centre, as a host Scene does: the image is
// the host arrays' (same floats, same camera shift), not a lost shape.
TEST_F(InSituDevice, DoublesFarFromTheOriginKeepTheirShape) {
  const HostArrays host;
  for (const double offset : {1e7, 1e15}) {
    std::vector<double> x = host.xd, y = host.yd, z = host.zd;
    for (double& v : x) v += offset;
    for (double& v : y) v -= 0.5 * offset;
    for (double& v : z) v += offset;
    DeviceArray xd(x), yd(y), zd(z);
    DeviceArray field(host.field);
    DeviceArray tets(host.tets);
    auto gpu = context();
    gpu->shareMesh(PointsView::separate(xd.data, yd.data, zd.data, host.points()),
                   TetsView::of(tets.data, host.cells()));
    gpu->shareField("density", ArrayView::of(field.data, host.points()));
    InSituContext hostArrays({.backend = BackendKind::Cuda});
    hostArrays.setSettings(settings());
    hostArrays.shareMesh(PointsView::separate(x.data(), y.data(), z.data(), host.points()),
                         TetsView::of(host.tets.data(), host.cells()));
    hostArrays.shareField("density", ArrayView::of(host.field.data(), host.points()));
    const Image& a = gpu->render();
    const Image& b = hostArrays.render();
    EXPECT_EQ(gpu->stats().bytesConverted, static_cast<std::uint64_t>(12 * host.points()));
    double difference = 0.0, drawn = 0.0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      difference +=
          std::abs(a.pixels[i].r - b.pixels[i].r) + std::abs(a.pixels[i].a - b.pixels[i].a);
      drawn += b.pixels[i].a;
    }
    // As the first test: the device sums the volumes in another order.
    EXPECT_LT(difference / static_cast<double>(a.pixels.size()), 1e-3) << "offset " << offset;
    EXPECT_GT(drawn / static_cast<double>(a.pixels.size()), 0.02) << "offset " << offset;
  }
}

TEST_F(InSituDevice, AnUpdateInPlaceRendersAsAFreshContext) {
  HostArrays host;
  DeviceMesh device(host);
  auto gpu = context();
  device.share(*gpu);
  gpu->render();
  for (std::size_t p = 0; p < host.field.size(); ++p)
    host.field[p] = 0.5f * host.field[p] + 0.25f * std::sin(4.0f * host.x[p]);
  device.field.write(host.field);  // the solver's step, on the GPU
  gpu->updateField("density");
  const Image updated = gpu->render();
  EXPECT_EQ(gpu->stats().bytesUploaded, 0u);
  EXPECT_EQ(gpu->stats().bytesConverted, 0u);
  auto fresh = context();
  device.share(*fresh);
  EXPECT_TRUE(identical(fresh->render(), updated));
}

TEST_F(InSituDevice, ASnapshotCopiesTheFieldOnTheDeviceAndFreesTheSolversArray) {
  HostArrays host;
  DeviceMesh device(host);
  InSituContext gpu({.backend = BackendKind::Cuda, .snapshotFields = true});
  gpu.setSettings(settings());
  device.share(gpu);
  // A first frame uploads the TF's table (FrameStats::bytesUploaded counts it);
  // the frame under test then uploads nothing.
  gpu.render();
  gpu.updateField("density");
  gpu.renderAsync();
  // The solver overwrites its field while the frame runs: the frame reads the copy.
  device.field.write(std::vector<float>(host.field.size(), 1e30f));
  gpu.waitFrame();
  EXPECT_EQ(gpu.stats().bytesUploaded, 0u);
  EXPECT_EQ(gpu.stats().bytesConverted, static_cast<std::uint64_t>(4 * host.points()));
  device.field.write(host.field);
  auto reference = context();
  device.share(*reference);
  EXPECT_TRUE(identical(reference->render(), gpu.image()));
}

TEST_F(InSituDevice, AnAsynchronousFrameAfterTheSolversEventGivesTheSynchronousImage) {
  const HostArrays host;
  DeviceMesh device(host);
  auto gpu = context();
  device.share(*gpu);
  const Image synchronous = gpu->render();
  // The solver's stream: some work, then the event the frame waits for.
  cudaStream_t solver = nullptr;
  cudaEvent_t stepDone = nullptr;
  ASSERT_EQ(cudaStreamCreateWithFlags(&solver, cudaStreamNonBlocking), cudaSuccess);
  ASSERT_EQ(cudaEventCreateWithFlags(&stepDone, cudaEventDisableTiming), cudaSuccess);
  std::vector<float> scratch(1 << 22, 1.0f);
  DeviceArray work(scratch);
  EXPECT_EQ(cudaMemsetAsync(work.data, 0, scratch.size() * sizeof(float), solver), cudaSuccess);
  EXPECT_EQ(cudaEventRecord(stepDone, solver), cudaSuccess);
  gpu->renderAsync(stepDone);
  gpu->waitFrame();
  EXPECT_TRUE(identical(gpu->image(), synchronous));
  EXPECT_EQ(gpu->stats().bytesUploaded, 0u);
  cudaEventDestroy(stepDone);
  cudaStreamDestroy(solver);
}

TEST_F(InSituDevice, ARendererOnTheSolversStreamGivesTheSameImage) {
  const HostArrays host;
  DeviceMesh device(host);
  auto own = context();
  device.share(*own);
  cudaStream_t solver = nullptr;
  ASSERT_EQ(cudaStreamCreate(&solver), cudaSuccess);
  {
    InSituContext onSolver({.backend = BackendKind::Cuda, .cudaStream = solver});
    onSolver.setSettings(settings());
    device.share(onSolver);
    EXPECT_TRUE(identical(onSolver.render(), own->render()));
  }
  cudaStreamDestroy(solver);
}

TEST_F(InSituDevice, BadDeviceInputIsAClearErrorAndChangesNothing) {
  HostArrays host;
  DeviceMesh device(host);
  auto gpu = context();
  device.share(*gpu);
  const Image before = gpu->render();

  std::vector<std::int32_t> broken = host.tets;
  broken[4 * 17 + 2] = static_cast<std::int32_t>(host.points());
  DeviceArray badTets(broken);
  try {
    gpu->shareMesh(PointsView::separate(device.x.data, device.y.data, device.z.data, host.points()),
                   TetsView::of(badTets.data, host.cells()));
    ADD_FAILURE() << "an index out of range was accepted";
  } catch (const InvalidMeshError& error) {
    EXPECT_NE(std::string(error.what()).find("tet 17"), std::string::npos) << error.what();
  }
  std::vector<float> nan = host.field;
  nan[3] = std::nanf("");
  DeviceArray badField(nan);
  EXPECT_THROW(gpu->shareField("density", ArrayView::of(badField.data, host.points())),
               InvalidMeshError);
  // Host and device arrays mixed.
  EXPECT_THROW(gpu->shareField("density", ArrayView::of(host.field.data(), host.points())),
               InvalidArgumentError);
  EXPECT_THROW(gpu->shareMesh(
                   PointsView::separate(device.x.data, device.y.data, host.z.data(), host.points()),
                   TetsView::of(device.tets.data, host.cells())),
               InvalidArgumentError);
  EXPECT_TRUE(identical(gpu->render(), before));

  // Device arrays on a CPU context.
  InSituContext cpu({.backend = BackendKind::Cpu});
  EXPECT_THROW(cpu.shareMesh(
                   PointsView::separate(device.x.data, device.y.data, device.z.data, host.points()),
                   TetsView::of(device.tets.data, host.cells())),
               UnsupportedError);
}

}  // namespace
}  // namespace pbvr
