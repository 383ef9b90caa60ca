// pbvr: the CUDA backend: buffers, the frame's kernels in order, what it
// keeps from frame to frame, and the frame's totals and timings. The kernels
// are defined in the .cuh files of this folder, which only this file
// includes (scene_kernels, budget_kernels, generate_kernel, image_kernels).
#include <cuda_runtime.h>

#include <thrust/iterator/counting_iterator.h>
#include <cub/device/device_select.cuh>

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "backend.hpp"
#include "budget_inputs.hpp"
#include "core/budget.hpp"
#include "cpu/parallel_for.hpp"
#include "cuda/budget_kernels.cuh"
#include "cuda/cuda_check.hpp"
#include "cuda/cuda_handles.hpp"
#include "cuda/device_buffer.hpp"
#include "cuda/device_frame.cuh"
#include "cuda/generate_kernel.cuh"
#include "cuda/host_memory.hpp"
#include "cuda/image_kernels.cuh"
#include "cuda/scene_kernels.cuh"
#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

constexpr int kBlock = 256;
constexpr int kCopyThreads = 4;

std::string mib(std::size_t bytes) {
  return std::to_string(bytes / (1024 * 1024)) + " MiB";
}

class CudaBackend final : public Backend {
 public:
  CudaBackend() {
    PBVR_CUDA_CHECK(cudaGetDevice(&device_));
    PBVR_CUDA_CHECK(cudaGetDeviceProperties(&properties_, device_));
    // A build for other architectures has no code for this GPU: say so now,
    // not at the first launch, so that Auto can fall back to the CPU.
    cudaFuncAttributes attributes{};
    if (const cudaError_t status = cudaFuncGetAttributes(&attributes, kGenerateKernels[0][0]);
        status != cudaSuccess) {
      cudaGetLastError();
      throw BackendUnavailableError(std::string("the CUDA backend has no code for this GPU (") +
                                    properties_.name + ", compute capability " +
                                    std::to_string(properties_.major) + "." +
                                    std::to_string(properties_.minor) +
                                    "); rebuild with CMAKE_CUDA_ARCHITECTURES including it (" +
                                    cudaGetErrorString(status) + ")");
    }
    // A persistent grid for generation: as many blocks as are resident at once.
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 2; ++d) {
        int perSm = 0;
        PBVR_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
            &perSm, kGenerateKernels[c][d], kGenerateBlock, 0));
        generateBlocks_[c][d] = std::max(perSm, 1) * properties_.multiProcessorCount;
      }
    // The solver that shares the GPU keeps priority: render on the lowest.
    int leastPriority = 0, greatestPriority = 0;
    PBVR_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&leastPriority, &greatestPriority));
    stream_ = createStream(cudaStreamNonBlocking, leastPriority);
    for (CudaEvent& event : events_) event = createEvent();
    // Mapped: the superimpose kernel writes the totals straight to the host.
    hostTotals_ = MappedHostArray<std::uint64_t>(kTotals);
  }

  BackendKind kind() const override { return BackendKind::Cuda; }

  void render(const Scene& scene, const FramePlan& plan, Frame& frame) override {
    frame.stats.device = properties_.name;
    const std::int64_t cells = scene.cellCount();
    const std::int64_t points = scene.pointCount();
    const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
    const bool upload = scene.id() != uploadedScene_;
    const bool toHost = plan.imageOnHost;
    reserveAll(scene, plan, upload);

    // Each stage ends at an event; a stage that enqueued nothing ends at the
    // one before and reports 0 ms, so that every frame lists the same stages
    // without paying for events that time nothing (a short frame's host
    // issues them while the GPU waits). Untimed frames record none.
    std::vector<const char*> stageNames;
    std::vector<int> stageEnds;
    int eventIndex = 0;
    auto mark = [&](const char* stage, bool enqueued = true) {
      if (!plan.stageTimes) return;
      if (stage != nullptr) stageNames.push_back(stage);
      if (enqueued) PBVR_CUDA_CHECK(cudaEventRecord(events_[eventIndex++].get(), stream_.get()));
      stageEnds.push_back(eventIndex - 1);
    };
    mark(nullptr);

    if (upload) {
      cache_.invalidate();
      uploadedScene_ = 0;
      copyToDevice(px_, scene.px());
      copyToDevice(py_, scene.py());
      copyToDevice(pz_, scene.pz());
      copyToDevice(scalar_, scene.scalar());
      copyToDevice(tets_, scene.tets());
      copyToDevice(volume_, scene.cellVolume());
      packKernel<<<blocksFor(points), kBlock, 0, stream_.get()>>>(
          px_.data(), py_.data(), pz_.data(), scalar_.data(), points, packed_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      uploadedScene_ = scene.id();
      mark("upload");
    }
    // A pageable copy costs about 10 us; a TF that stays (camera moves,
    // progressive frames) is not copied again.
    if (*plan.tfTable != uploadedTf_) {
      uploadedTf_.clear();
      copyToDevice(tf_, *plan.tfTable);
      uploadedTf_ = *plan.tfTable;
    }
    const TfView tf = plan.tfView(tf_.data());
    const int gridCells = blocksFor(cells);

    if (plan.classification == kPre) {
      classifyKernel<<<blocksFor(points), kBlock, 0, stream_.get()>>>(tf, scalar_.data(), points,
                                                                      vertexColor_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      mark("classify");
    }

    const SceneView view{px_.data(),        py_.data(),     pz_.data(),
                         tets_.data(),      scalar_.data(), vertexColor_.data(),
                         cellBound_.data(), cells,          packed_.data()};
    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    // Bounds, live cells with their means, counts and prefix sum: each kept
    // while its inputs stay (budget_inputs.hpp); a camera move in paper mode
    // reuses all of them, a new seed only the first two.
    const BoundInputs inputs = BoundInputs::of(scene, plan);
    const bool boundsHeld = cache_.boundsValid(inputs);
    const bool meansHeld = cache_.meansValid(inputs, plan.particleBudget);
    const bool countsHeld = meansHeld && cache_.countsValid(inputs, plan.seed, plan.particleBudget);
    if (!boundsHeld) {
      cache_.invalidate();
      PBVR_CUDA_CHECK(cudaMemsetAsync(totals_.data() + kBoundSum, 0, 2 * sizeof(unsigned long long),
                                      stream_.get()));
      boundKernel<<<gridCells, kBlock, 0, stream_.get()>>>(
          view, particleFrame, volume_.data(), plan.candidatesPerBoundVolume, cellBound_.data(),
          totals_.data() + kBoundSum);
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    if (!meansHeld) {
      cache_.invalidateMeans();
      std::size_t selectBytes = selectBytes_;
      PBVR_CUDA_CHECK(cub::DeviceSelect::If(
          selectTemp_.data(), selectBytes, thrust::counting_iterator<std::int64_t>(0),
          liveCells_.data(), totals_.data() + kLiveCount, cells,
          HasMean{volume_.data(), cellBound_.data(), plan.candidatesPerBoundVolume},
          stream_.get()));
      liveMeansKernel<<<gridCells, kBlock, 0, stream_.get()>>>(
          plan.density, liveCells_.data(), totals_.data() + kLiveCount, volume_.data(),
          cellBound_.data(), plan.candidatesPerBoundVolume, totals_.data() + kBoundSum,
          plan.particleBudget, liveMeans_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    // The generate kernel's counters start at zero, and so do the count words
    // when the counts are drawn anew: as the last frame's superimpose left
    // them, or (after a frame that failed, and at the first) from a memset.
    // The cache forgets the old counts before their pair is given up, so that
    // no later frame can take them as held after this one fails.
    if (!countsHeld) {
      cache_.invalidateCounts();
      countPair_ = 1 - countPair_;
    }
    const bool budgetEnqueued = !countsHeld || !countersEmptied_;
    if (!countersEmptied_)
      PBVR_CUDA_CHECK(cudaMemsetAsync(
          totals_.data() + kEmitted, 0,
          ((countsHeld ? kCountWords : kBoundSum) - kEmitted) * sizeof(unsigned long long),
          stream_.get()));
    countersEmptied_ = false;
    unsigned long long* counts = totals_.data() + countWords(countPair_);
    const SlotCounter counter = SlotCounter::forCells(cells);
    if (!countsHeld) {
      // Until the frame that compacts them ends, the host does not know how
      // many cells are live: that frame's grid is sized for all.
      const std::int64_t countItems = meansHeld ? hostLiveCount_ : cells;
      drawCountsKernel<<<blocksFor(countItems), kBlock, 0, stream_.get()>>>(
          liveMeans_.data(), liveCells_.data(), plan.seed, counter,
          static_cast<std::int64_t>(std::min(slotCells_.capacity(), offsets_.capacity() - 1)),
          slotCells_.data(), offsets_.data(), totals_.data() + kLiveCount, counts);
      PBVR_CUDA_CHECK(cudaGetLastError());
    }
    mark("budget", budgetEnqueued);

    // The previous frame's superimpose left its subpixels empty; clear only
    // what it did not cover (a new or larger buffer, or a frame that failed).
    bool clearEnqueued = false;
    if (emptyKeys_ < plan.subpixelCount()) {
      PBVR_CUDA_CHECK(cudaMemsetAsync(keys_.data(), 0xff,
                                      plan.subpixelCount() * sizeof(std::uint64_t),
                                      stream_.get()));  // all bits set = kEmptyKey
      clearEnqueued = true;
    }
    emptyKeys_ = 0;
    if (++tileStamp_ == 0) {  // wrapped around: no stamp may be mistaken for this frame's
      PBVR_CUDA_CHECK(cudaMemsetAsync(
          tileStamps_.data(), 0, tileStamps_.capacity() * sizeof(std::uint32_t), stream_.get()));
      tileStamp_ = 1;
      clearEnqueued = true;
    }
    const TileMarks marks{tileStamps_.data(), tileStamp_, tilesX(plan)};
    mark("clear", clearEnqueued);

    kGenerateKernels[plan.classification][plan.density]<<<
        generateBlocks_[plan.classification][plan.density], kGenerateBlock, 0, stream_.get()>>>(
        view, particleFrame, counter, slotCells_.data(), offsets_.data(), keys_.data(), marks,
        counts, totals_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("generate");

    SuperimposeView superimpose = plan.superimpose;
    superimpose.tf = tf;
    const WrittenImage written{plan.gaussian ? unfiltered_.data() : image_.data(),
                               plan.width,
                               plan.height,
                               plan.level,
                               emptyPixel(superimpose),
                               tileStamp_};
    const bool keepEmpty = written_.precedes(written);
    const dim3 block2d(16, 16);
    const dim3 grid2d((plan.width + 15) / 16, (plan.height + 15) / 16);
    superimposeKernel<<<grid2d, block2d, 0, stream_.get()>>>(
        keys_.data(), superimpose, marks, keepEmpty, written.target, totals_.data(), countPair_,
        hostTotals_.device());
    PBVR_CUDA_CHECK(cudaGetLastError());
    mark("superimpose");
    if (plan.gaussian) {
      gaussianKernel<<<grid2d, block2d, 0, stream_.get()>>>(unfiltered_.data(), plan.width,
                                                            plan.height, image_.data());
      PBVR_CUDA_CHECK(cudaGetLastError());
      mark("gaussian");
    }

    if (toHost)
      PBVR_CUDA_CHECK(cudaMemcpyAsync(hostImage_.data(), image_.data(), pixels * sizeof(Rgba),
                                      cudaMemcpyDeviceToHost, stream_.get()));
    mark("download", toHost);
    PBVR_CUDA_CHECK(cudaStreamSynchronize(stream_.get()));
    emptyKeys_ = plan.subpixelCount();
    written_ = written;
    countersEmptied_ = true;
    if (!boundsHeld) cache_.boundsMade(inputs);
    if (!meansHeld) {
      cache_.meansMade(plan.particleBudget);
      hostLiveCount_ = static_cast<std::int64_t>(hostTotals_.host()[kLiveCount]);
    }
    if (hostTotals_.host()[countWords(countPair_) + kCountsOverflowed] != 0)  // counts not kept
      throw InvalidArgumentError(
          "the frame draws more than 2^" + std::to_string(counter.candidateBits) +
          " candidates, more than the CUDA backend can lay out for a mesh of " +
          std::to_string(cells) + " cells; lower the particle budget or the density");
    if (!countsHeld) cache_.countsMade(plan.seed, plan.particleBudget);

    if (toHost) {
      // One host thread copies about 10 GB/s, which for a 1200x800 float image
      // costs more than the whole GPU frame; several threads share the copy.
      const auto copyStart = std::chrono::steady_clock::now();
      Rgba* destination = frame.image.pixels.data();
      parallelFor(std::min(kCopyThreads, resolveThreadCount(0)), static_cast<std::int64_t>(pixels),
                  1 << 16, [&](std::int64_t begin, std::int64_t end) {
                    std::copy(hostImage_.data() + begin, hostImage_.data() + end,
                              destination + begin);
                  });
      hostCopyMs_ =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - copyStart)
              .count();
    } else {
      frame.devicePixels = image_.data();
    }

    for (std::size_t i = 0; i < stageNames.size(); ++i) {
      float ms = 0.0f;
      if (stageEnds[i + 1] != stageEnds[i])
        PBVR_CUDA_CHECK(cudaEventElapsedTime(&ms, events_[stageEnds[i]].get(),
                                             events_[stageEnds[i + 1]].get()));
      frame.stats.stageMs.emplace_back(stageNames[i], ms);
    }
    if (toHost && plan.stageTimes)
      frame.stats.stageMs.emplace_back("host_copy", hostCopyMs_);  // pinned -> image
    frame.stats.budgetReused = countsHeld;
    frame.stats.particlesGenerated = hostTotals_.host()[kGenerated];
    frame.stats.particlesEmitted = hostTotals_.host()[kEmitted];
    frame.stats.particlesProjected = hostTotals_.host()[kProjected];
    frame.stats.particlesCulled = hostTotals_.host()[kCulled];
    frame.stats.expectedCandidates =
        fixedTotal(hostTotals_.host()[kBoundSum], hostTotals_.host()[kBoundSum + 1]);
    frame.stats.densityScale =
        plan.density == kOpacityDensity
            ? budgetScale(frame.stats.expectedCandidates, plan.particleBudget)
            : 1.0;
  }

 private:
  int blocksFor(std::int64_t n) const {
    const std::int64_t blocks = (n + kBlock - 1) / kBlock;
    return static_cast<int>(
        std::min<std::int64_t>(std::max<std::int64_t>(blocks, 1), persistentBlocks()));
  }
  int persistentBlocks() const { return properties_.multiProcessorCount * 8; }
  static int tilesX(const FramePlan& plan) {
    return ((plan.width * plan.level - 1) >> kTileShift) + 1;
  }
  static std::size_t tileCount(const FramePlan& plan) {
    return static_cast<std::size_t>(tilesX(plan)) *
           static_cast<std::size_t>(((plan.height * plan.level - 1) >> kTileShift) + 1);
  }

  template <typename T>
  void copyToDevice(DeviceBuffer<T>& buffer, const std::vector<T>& values) {
    buffer.reserve(values.size());
    PBVR_CUDA_CHECK(cudaMemcpyAsync(buffer.data(), values.data(), values.size() * sizeof(T),
                                    cudaMemcpyHostToDevice, stream_.get()));
  }

  /// Estimates what the frame will allocate, refuses it with a clear message
  /// when it does not fit, then allocates.
  void reserveAll(const Scene& scene, const FramePlan& plan, bool upload) {
    const auto cells = static_cast<std::size_t>(scene.cellCount());
    const auto points = static_cast<std::size_t>(scene.pointCount());
    const std::size_t pixels = static_cast<std::size_t>(plan.width) * plan.height;
    // The selection's temporary storage depends only on the cell count; the
    // query costs host time in every frame of a short one.
    if (scene.cellCount() != selectCells_) {
      selectBytes_ = 0;
      PBVR_CUDA_CHECK(cub::DeviceSelect::If(
          nullptr, selectBytes_, thrust::counting_iterator<std::int64_t>(0),
          static_cast<std::int64_t*>(nullptr), static_cast<unsigned long long*>(nullptr),
          scene.cellCount(), HasMean{nullptr, nullptr, 0.0}));
      selectCells_ = scene.cellCount();
    }
    const std::size_t selectBytes = selectBytes_;
    const std::size_t keyBytes = keys_.growthBytes(plan.subpixelCount());
    const std::size_t tiles = tileCount(plan);
    const std::size_t slots = cells;  // one for each cell that draws (SlotCounter)
    std::size_t needed = keyBytes + liveCells_.growthBytes(cells) + liveMeans_.growthBytes(cells) +
                         slotCells_.growthBytes(slots) + offsets_.growthBytes(slots + 1) +
                         tileStamps_.growthBytes(tiles) + selectTemp_.growthBytes(selectBytes) +
                         image_.growthBytes(pixels) +
                         (plan.gaussian ? unfiltered_.growthBytes(pixels) : 0) +
                         (plan.classification == kPre ? vertexColor_.growthBytes(points) : 0) +
                         tf_.growthBytes(plan.tfTable->size()) + cellBound_.growthBytes(cells);
    if (upload)
      needed += 4 * sizeof(float) * points + packed_.growthBytes(points) +
                4 * sizeof(std::int32_t) * cells + sizeof(double) * cells;
    if (needed > 0) {
      std::size_t freeBytes = 0, totalBytes = 0;
      PBVR_CUDA_CHECK(cudaMemGetInfo(&freeBytes, &totalBytes));
      if (needed > freeBytes)
        throw OutOfMemoryError("the frame needs " + mib(needed) +
                               " more GPU memory (subpixel buffer " + std::to_string(plan.width) +
                               "x" + std::to_string(plan.height) + " at level " +
                               std::to_string(plan.level) + ": " + mib(plan.subpixelCount() * 8) +
                               "), but only " + mib(freeBytes) + " of " + mib(totalBytes) +
                               " are free; lower the image size or the subpixel level");
    }
    if (keys_.growthBytes(plan.subpixelCount()) > 0) emptyKeys_ = 0;
    keys_.reserve(plan.subpixelCount());
    if (tileStamps_.growthBytes(tiles) > 0) {
      tileStamps_.reserve(tiles);
      PBVR_CUDA_CHECK(
          cudaMemsetAsync(tileStamps_.data(), 0, tiles * sizeof(std::uint32_t), stream_.get()));
      tileStamp_ = 0;
    }
    liveCells_.reserve(cells);
    liveMeans_.reserve(cells);
    slotCells_.reserve(slots);
    offsets_.reserve(slots + 1);
    selectTemp_.reserve(selectBytes);
    image_.reserve(pixels);
    if (plan.gaussian) unfiltered_.reserve(pixels);
    if (plan.classification == kPre) vertexColor_.reserve(points);
    totals_.reserve(kTotals);
    cellBound_.reserve(cells);
    if (upload) packed_.reserve(points);
    if (plan.imageOnHost && !hostImage_.tryReserve(pixels))
      throw OutOfMemoryError("the image needs " + mib(pixels * sizeof(Rgba)) +
                             " of pinned host memory, which could not be allocated");
  }

  int device_ = 0;
  cudaDeviceProp properties_{};
  std::uint64_t uploadedScene_ = 0;
  DeviceBuffer<float> px_, py_, pz_, scalar_;
  DeviceBuffer<std::int32_t> tets_;
  DeviceBuffer<double> volume_, cellBound_;
  DeviceBuffer<Rgba> tf_, vertexColor_, image_, unfiltered_;
  DeviceBuffer<std::uint64_t> keys_;
  // Leading keys known to be kEmptyKey: superimpose empties what it reads.
  std::size_t emptyKeys_ = 0;
  DeviceBuffer<std::uint32_t> tileStamps_;  // TileMarks
  std::uint32_t tileStamp_ = 0;
  // The live cells (their number is totals_[kLiveCount]) and their means;
  // the slots of the counts (SlotCounter, the count words): each one's
  // cell and first candidate (+ the total).
  DeviceBuffer<std::int64_t> liveCells_, slotCells_;
  DeviceBuffer<PoissonMean> liveMeans_;
  DeviceBuffer<std::uint64_t> offsets_;
  std::int64_t hostLiveCount_ = 0;  // valid while the means are held
  int countPair_ = 0;               // the count words in use (countWords)
  bool countersEmptied_ = false;    // by the last frame, which completed
  DeviceBuffer<unsigned char> selectTemp_;
  std::size_t selectBytes_ = 0;  // for selectCells_ cells
  std::int64_t selectCells_ = -1;
  DeviceBuffer<unsigned long long> totals_;
  WrittenImage written_;          // by the last frame that completed
  std::vector<Rgba> uploadedTf_;  // what tf_ holds
  DeviceBuffer<PackedPoint> packed_;
  BudgetCache cache_;
  int generateBlocks_[3][2] = {};  // per mode: as many as are resident at once
  double hostCopyMs_ = 0.0;
  // Members are released in reverse: the events, the pinned memory and the
  // stream before the device buffers.
  CudaStream stream_;
  MappedHostArray<std::uint64_t> hostTotals_;  // the frame's totals, mapped
  PinnedBuffer<Rgba> hostImage_;               // the download's target
  std::array<CudaEvent, 12> events_;
};

}  // namespace

int cudaDeviceCount() {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" status
    return 0;
  }
  return count;
}

void copyFromDevice(const Rgba* device, std::size_t count, Rgba* host) {
  PBVR_CUDA_CHECK(cudaMemcpy(host, device, count * sizeof(Rgba), cudaMemcpyDeviceToHost));
}

std::unique_ptr<Backend> makeCudaBackend() {
  if (cudaDeviceCount() <= 0)
    throw BackendUnavailableError("the CUDA backend is not available: no CUDA device was found");
  return std::make_unique<CudaBackend>();
}

}  // namespace pbvr::detail
