// pbvr: the CUDA backend: buffers, the frame's kernels in order, what it
// keeps from frame to frame, and the frame's totals and timings. The kernels
// are defined in the .cuh files of this folder, which only this file
// includes (scene_kernels, budget_kernels, generate_kernel, image_kernels);
// the runtime's handles are owned by the types of cuda_handles.hpp,
// host_memory.hpp and device_buffer.hpp, and the stage timings kept by
// stage_timer.hpp.
#include <cuda_runtime.h>

#include <thrust/iterator/counting_iterator.h>
#include <cub/device/device_select.cuh>

#include <algorithm>
#include <chrono>
#include <optional>
#include <span>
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
#include "cuda/stage_timer.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

constexpr int kBlock = 256;
constexpr int kCopyThreads = 4;

std::string mib(std::size_t bytes) {
  return std::to_string(bytes / (1024 * 1024)) + " MiB";
}

/// Which parts of the budget the frame keeps from the frames before
/// (budget_inputs.hpp); each implies the one before.
struct BudgetHeld {
  bool bounds = false, means = false, counts = false;
};

class CudaBackend final : public Backend {
 public:
  /// `external`: the caller's stream to render on (its priority and order),
  /// or null for a stream of the backend's own at the lowest priority.
  explicit CudaBackend(cudaStream_t external) : external_(external) {
    PBVR_CUDA_CHECK(cudaGetDevice(&device_));
    PBVR_CUDA_CHECK(cudaGetDeviceProperties(&properties_, device_));
    requireCodeForDevice();
    sizeGenerateGrids();
    // The solver that shares the GPU keeps priority: render on the lowest.
    int leastPriority = 0, greatestPriority = 0;
    PBVR_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&leastPriority, &greatestPriority));
    if (external_ == nullptr) stream_ = createStream(cudaStreamNonBlocking, leastPriority);
    done_ = createEvent(cudaEventDisableTiming);
    for (CudaEvent& event : events_) event = createEvent();
    // Mapped: the superimpose kernel writes the totals straight to the host.
    hostTotals_ = MappedHostArray<std::uint64_t>(kTotals);
  }

  BackendKind kind() const override { return BackendKind::Cuda; }

  /// The host image, then the subpixel keys (the frame's largest GPU
  /// array), before the renderer allocates the image; reserveAll checks the
  /// rest of the frame's growth.
  void checkFrameMemory(const FramePlan& plan, std::uint64_t hostImageBytes) const override {
    Backend::checkFrameMemory(plan, hostImageBytes);
    requireFreeMemory(keys_.growthBytes(plan.subpixelCount()), plan);
  }

  /// The frame's stages in the stream, in order; the host waits for the GPU
  /// once, after the download.
  void render(const Scene& scene, const FramePlan& plan, Frame& frame) override {
    begin(scene, plan, frame, {});
    complete(frame);
  }

  /// Enqueues the frame (after `order.waitEvent`, when given) and returns:
  /// the host does not wait for the GPU until complete().
  void begin(const Scene& scene, const FramePlan& plan, Frame& frame,
             const FrameOrder& order) override {
    if (pending_) complete(*pendingFrame_);  // one frame in flight at a time
    frame.stats.device = properties_.name;
    bytesUploaded_ = 0;
    if (order.waitEvent != nullptr)
      PBVR_CUDA_CHECK(cudaStreamWaitEvent(stream(), static_cast<cudaEvent_t>(order.waitEvent), 0));
    const bool upload = scene.id() != uploadedScene_;
    reserveAll(scene, plan, upload);
    try {
      enqueue(scene, plan, upload);
    } catch (...) {
      pending_.reset();  // no frame in flight after a failure
      throw;
    }
    pendingFrame_ = &frame;
  }

  void enqueue(const Scene& scene, const FramePlan& plan, bool upload) {
    Pending& p = pending_.emplace(plan, events_, stream());
    StageTimer& stages = p.stages;
    if (upload && scene.onDevice()) {
      bindDeviceScene(scene);
      stages.end("upload");
    } else if (upload) {
      uploadScene(scene);
      stages.end("upload");
    }
    const TfView tf = uploadTf(plan);
    if (plan.classification == kPre) {
      classify(tf, scene.pointCount());
      stages.end("classify");
    }
    const SceneView view = sceneView(scene.cellCount());
    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    p.inputs = BoundInputs::of(scene, plan);
    p.held = heldBudget(p.inputs, plan);
    p.counter = SlotCounter::forCells(scene.cellCount());
    p.cells = scene.cellCount();
    stages.end("budget", budget(view, particleFrame, plan, p.held, p.counter));
    stages.end("clear", clearSubpixels(plan));
    const TileMarks marks = tileMarks(plan);
    generate(view, particleFrame, plan, p.counter, marks);
    stages.end("generate");
    if (keysTarget_ != nullptr) {
      downloadKeys(plan, *keysTarget_);
      stages.end("download_keys");
    }
    p.written = superimpose(plan, tf, marks);
    stages.end("superimpose");
    if (plan.gaussian) {
      gaussian(plan);
      stages.end("gaussian");
    }
    stages.end("download", download(plan));
    stages.finish();
    PBVR_CUDA_CHECK(cudaEventRecord(done_.get(), stream()));
  }

  /// A frame whose keys, and its tiles' marks, are copied to `keys` after
  /// generation; superimpose still runs, since it hands the totals to the
  /// host and empties the keys for the next frame.
  void renderKeys(const Scene& scene, const FramePlan& plan, KeyFrame& keys) override {
    FramePlan keysPlan = plan;
    keysPlan.imageOnHost = false;
    Frame frame;
    keysTarget_ = &keys;
    try {
      begin(scene, keysPlan, frame, {});
      complete(frame);
    } catch (...) {
      keysTarget_ = nullptr;
      throw;
    }
    keysTarget_ = nullptr;
    keys.stats = std::move(frame.stats);
  }

  bool ready() override {
    if (!pending_) return true;
    const cudaError_t status = cudaEventQuery(done_.get());
    if (status == cudaErrorNotReady) return false;
    PBVR_CUDA_CHECK(status);
    return true;
  }

  /// Waits for the frame begin() enqueued and fills `frame` from it.
  void complete(Frame& frame) override {
    if (!pending_) return;
    // Whatever happens below, the frame is no longer in flight.
    Pending p = std::move(*pending_);
    pending_.reset();
    pendingFrame_ = nullptr;
    PBVR_CUDA_CHECK(cudaEventSynchronize(done_.get()));
    const FramePlan& plan = p.plan;
    frameCompleted(plan, p.inputs, p.held, p.written, p.counter, p.cells);
    const double hostCopyMs = deliverImage(plan, frame);
    p.stages.report(frame.stats.stageMs);
    frame.stats.gpuMs = p.stages.gpuMs();
    if (plan.imageOnHost && plan.stageTimes)
      frame.stats.stageMs.emplace_back("host_copy", hostCopyMs);  // pinned -> image
    reportTotals(plan, p.held, frame.stats);
    frame.stats.bytesUploaded = bytesUploaded_;
    frame.stats.bytesDownloaded = plan.imageOnHost ? pixelCount(plan) * sizeof(Rgba) : 0;
  }

 private:
  // --- Construction ---

  /// A build for other architectures has no code for this GPU: say so now,
  /// not at the first launch, so that Auto can fall back to the CPU.
  void requireCodeForDevice() const {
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
  }

  /// A persistent grid for generation: as many blocks as are resident at once.
  void sizeGenerateGrids() {
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 2; ++d) {
        int perSm = 0;
        PBVR_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
            &perSm, kGenerateKernels[c][d], kGenerateBlock, 0));
        generateBlocks_[c][d] = std::max(perSm, 1) * properties_.multiProcessorCount;
      }
  }

  // --- Memory, before the frame enqueues anything ---

  /// Estimates what the frame will allocate, refuses it with a clear message
  /// when it does not fit, then allocates.
  void reserveAll(const Scene& scene, const FramePlan& plan, bool upload) {
    const auto cells = static_cast<std::size_t>(scene.cellCount());
    const auto points = static_cast<std::size_t>(scene.pointCount());
    const std::size_t pixels = pixelCount(plan);
    const std::size_t selectBytes = selectionBytes(scene.cellCount());
    const std::size_t tiles = tileCount(plan);
    const std::size_t slots = cells;  // one for each cell that draws (SlotCounter)
    requireFreeMemory(growthBytes(scene, plan, upload, selectBytes), plan);
    if (keys_.growthBytes(plan.subpixelCount()) > 0) emptyKeys_ = 0;
    keys_.reserve(plan.subpixelCount());
    if (tileStamps_.growthBytes(tiles) > 0) {
      tileStamps_.reserve(tiles);
      PBVR_CUDA_CHECK(
          cudaMemsetAsync(tileStamps_.data(), 0, tiles * sizeof(std::uint32_t), stream()));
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

  /// The selection's temporary storage depends only on the cell count; the
  /// query costs host time in every frame of a short one.
  std::size_t selectionBytes(std::int64_t cells) {
    if (cells != selectCells_) {
      selectBytes_ = 0;
      PBVR_CUDA_CHECK(cub::DeviceSelect::If(
          nullptr, selectBytes_, thrust::counting_iterator<std::int64_t>(0),
          static_cast<std::int64_t*>(nullptr), static_cast<unsigned long long*>(nullptr), cells,
          HasMean{nullptr, nullptr, 0.0}));
      selectCells_ = cells;
    }
    return selectBytes_;
  }

  /// GPU memory that reserveAll newly allocates.
  std::size_t growthBytes(const Scene& scene, const FramePlan& plan, bool upload,
                          std::size_t selectBytes) const {
    const auto cells = static_cast<std::size_t>(scene.cellCount());
    const auto points = static_cast<std::size_t>(scene.pointCount());
    const std::size_t pixels = pixelCount(plan);
    const std::size_t slots = cells;
    std::size_t needed = keys_.growthBytes(plan.subpixelCount()) + liveCells_.growthBytes(cells) +
                         liveMeans_.growthBytes(cells) + slotCells_.growthBytes(slots) +
                         offsets_.growthBytes(slots + 1) +
                         tileStamps_.growthBytes(tileCount(plan)) +
                         selectTemp_.growthBytes(selectBytes) + image_.growthBytes(pixels) +
                         (plan.gaussian ? unfiltered_.growthBytes(pixels) : 0) +
                         (plan.classification == kPre ? vertexColor_.growthBytes(points) : 0) +
                         tf_.growthBytes(plan.tfTable->size()) + cellBound_.growthBytes(cells);
    if (upload) needed += packed_.growthBytes(points);
    if (upload && !scene.onDevice())
      needed +=
          4 * sizeof(float) * points + 4 * sizeof(std::int32_t) * cells + sizeof(double) * cells;
    return needed;
  }

  void requireFreeMemory(std::size_t needed, const FramePlan& plan) const {
    if (needed == 0) return;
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

  // --- The frame's stages, in the order render enqueues them ---

  /// The scene's arrays, and its points packed for the cells' loads. The
  /// budget held was the old scene's. A field update of the mesh already
  /// here (same meshId) uploads only the field.
  void uploadScene(const Scene& scene) {
    const std::int64_t points = scene.pointCount();
    cache_.invalidate();
    uploadedScene_ = 0;
    if (scene.meshId() != uploadedMesh_) {
      uploadedMesh_ = 0;
      copyToDevice(px_, scene.px());
      copyToDevice(py_, scene.py());
      copyToDevice(pz_, scene.pz());
      copyToDevice(tets_, scene.tets());
      copyToDevice(volume_, std::span<const double>(scene.cellVolume()));
      if (!scene.cellIds().empty()) copyToDevice(cellIds_, scene.cellIds());
      uploadedMesh_ = scene.meshId();
    }
    copyToDevice(scalar_, scene.scalar());
    in_ = {px_.data(), py_.data(), pz_.data(), tets_.data(), scalar_.data(), volume_.data()};
    in_.cellIds = scene.cellIds().empty() ? nullptr : cellIds_.data();
    in_.firstCellId = scene.firstCellId();
    packKernel<<<blocksFor(points), kBlock, 0, stream()>>>(in_.px, in_.py, in_.pz, in_.scalar,
                                                           points, packed_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    uploadedScene_ = scene.id();
  }

  /// A scene in GPU memory (the in-situ context's): its arrays are read
  /// where they are; only the points are packed for the cells' loads (a
  /// device-side pass, no copy between host and device).
  void bindDeviceScene(const Scene& scene) {
    const std::int64_t points = scene.pointCount();
    cache_.invalidate();
    uploadedScene_ = 0;
    uploadedMesh_ = 0;  // the own mesh buffers no longer match in_
    in_ = {scene.px().data(),   scene.py().data(),     scene.pz().data(),
           scene.tets().data(), scene.scalar().data(), scene.deviceCellVolume()};
    packKernel<<<blocksFor(points), kBlock, 0, stream()>>>(in_.px, in_.py, in_.pz, in_.scalar,
                                                           points, packed_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
    uploadedScene_ = scene.id();
  }

  /// The TF for the kernels. A pageable copy costs about 10 us; a TF that
  /// stays (camera moves, progressive frames) is not copied again.
  TfView uploadTf(const FramePlan& plan) {
    if (*plan.tfTable != uploadedTf_) {
      uploadedTf_.clear();
      copyToDevice(tf_, std::span<const Rgba>(*plan.tfTable));
      uploadedTf_ = *plan.tfTable;
    }
    return plan.tfView(tf_.data());
  }

  /// Pre-classification: the vertices' colours.
  void classify(const TfView& tf, std::int64_t points) {
    classifyKernel<<<blocksFor(points), kBlock, 0, stream()>>>(tf, in_.scalar, points,
                                                               vertexColor_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
  }

  SceneView sceneView(std::int64_t cells) const {
    SceneView view{
        in_.px, in_.py,        in_.pz, in_.tets, in_.scalar, vertexColor_.data(), cellBound_.data(),
        cells,  packed_.data()};
    view.cellIds = in_.cellIds;
    view.firstCellId = in_.firstCellId;
    return view;
  }

  BudgetHeld heldBudget(const BoundInputs& inputs, const FramePlan& plan) const {
    BudgetHeld held;
    held.bounds = cache_.boundsValid(inputs);
    const DomainKey domain = DomainKey::of(plan);
    held.means = cache_.meansValid(inputs, plan.particleBudget, domain);
    held.counts = held.means && cache_.countsValid(inputs, plan.seed, plan.particleBudget, domain);
    return held;
  }

  /// Bounds, live cells with their means, counts and prefix sum: each kept
  /// while its inputs stay (budget_inputs.hpp); a camera move in paper mode
  /// reuses all of them, a new seed only the first two. Returns whether it
  /// enqueued work.
  bool budget(const SceneView& view, const ParticleFrame& particleFrame, const FramePlan& plan,
              const BudgetHeld& held, const SlotCounter& counter) {
    if (!held.bounds) makeBounds(view, particleFrame, plan);
    if (!held.means) makeMeans(plan, view.cellCount);
    // The generate kernel's counters start at zero, and so do the count words
    // when the counts are drawn anew: as the last frame's superimpose left
    // them, or (after a frame that failed, and at the first) from a memset.
    // The cache forgets the old counts before their pair is given up, so that
    // no later frame can take them as held after this one fails.
    if (!held.counts) {
      cache_.invalidateCounts();
      countPair_ = 1 - countPair_;
    }
    const bool enqueued = !held.counts || !countersEmptied_;
    if (!countersEmptied_)
      PBVR_CUDA_CHECK(cudaMemsetAsync(
          totals_.data() + kEmitted, 0,
          ((held.counts ? kCountWords : kBoundSum) - kEmitted) * sizeof(unsigned long long),
          stream()));
    countersEmptied_ = false;
    if (!held.counts) drawCounts(plan, held.means, counter, view.cellCount);
    return enqueued;
  }

  /// The cells' bounds and the sum of their means.
  void makeBounds(const SceneView& view, const ParticleFrame& particleFrame,
                  const FramePlan& plan) {
    cache_.invalidate();
    PBVR_CUDA_CHECK(
        cudaMemsetAsync(totals_.data() + kBoundSum, 0, 2 * sizeof(unsigned long long), stream()));
    boundKernel<<<blocksFor(view.cellCount), kBlock, 0, stream()>>>(
        view, particleFrame, in_.volume, plan.candidatesPerBoundVolume, cellBound_.data(),
        totals_.data() + kBoundSum);
    PBVR_CUDA_CHECK(cudaGetLastError());
  }

  /// The live cells, compacted, and their means.
  void makeMeans(const FramePlan& plan, std::int64_t cells) {
    cache_.invalidateMeans();
    std::size_t selectBytes = selectBytes_;
    PBVR_CUDA_CHECK(cub::DeviceSelect::If(
        selectTemp_.data(), selectBytes, thrust::counting_iterator<std::int64_t>(0),
        liveCells_.data(), totals_.data() + kLiveCount, cells,
        HasMean{in_.volume, cellBound_.data(), plan.candidatesPerBoundVolume}, stream()));
    liveMeansKernel<<<blocksFor(cells), kBlock, 0, stream()>>>(
        plan.density, liveCells_.data(), totals_.data() + kLiveCount, in_.volume, cellBound_.data(),
        plan.candidatesPerBoundVolume, totals_.data() + kBoundSum, DomainKey::of(plan),
        plan.particleBudget, liveMeans_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
  }

  /// The seed's counts, into the count words in use (empty).
  void drawCounts(const FramePlan& plan, bool meansHeld, const SlotCounter& counter,
                  std::int64_t cells) {
    // Until the frame that compacts them ends, the host does not know how
    // many cells are live: that frame's grid is sized for all.
    const std::int64_t countItems = meansHeld ? hostLiveCount_ : cells;
    drawCountsKernel<<<blocksFor(countItems), kBlock, 0, stream()>>>(
        liveMeans_.data(), liveCells_.data(), sceneView(cells), plan.seed, counter,
        static_cast<std::int64_t>(std::min(slotCells_.capacity(), offsets_.capacity() - 1)),
        slotCells_.data(), offsets_.data(), totals_.data() + kLiveCount, countWordsInUse());
    PBVR_CUDA_CHECK(cudaGetLastError());
  }

  /// The previous frame's superimpose left its subpixels empty; clears only
  /// what it did not cover (a new or larger buffer, or a frame that failed),
  /// and the tiles' stamps when this frame's wraps around. Returns whether it
  /// enqueued work.
  bool clearSubpixels(const FramePlan& plan) {
    bool enqueued = false;
    if (emptyKeys_ < plan.subpixelCount()) {
      PBVR_CUDA_CHECK(cudaMemsetAsync(keys_.data(), 0xff,
                                      plan.subpixelCount() * sizeof(std::uint64_t),
                                      stream()));  // all bits set = kEmptyKey
      enqueued = true;
    }
    emptyKeys_ = 0;
    if (++tileStamp_ == 0) {  // wrapped around: no stamp may be mistaken for this frame's
      PBVR_CUDA_CHECK(cudaMemsetAsync(tileStamps_.data(), 0,
                                      tileStamps_.capacity() * sizeof(std::uint32_t), stream()));
      tileStamp_ = 1;
      enqueued = true;
    }
    return enqueued;
  }

  TileMarks tileMarks(const FramePlan& plan) {
    return {tileStamps_.data(), tileStamp_, tilesX(plan)};
  }

  /// Candidates generated, emitted and projected into the subpixel keys.
  void generate(const SceneView& view, const ParticleFrame& particleFrame, const FramePlan& plan,
                const SlotCounter& counter, const TileMarks& marks) {
    kGenerateKernels[plan.classification][plan.density]<<<
        generateBlocks_[plan.classification][plan.density], kGenerateBlock, 0, stream()>>>(
        view, particleFrame, counter, slotCells_.data(), offsets_.data(), keys_.data(), marks,
        countWordsInUse(), totals_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
  }

  /// The keys and the tiles' stamps into host memory (pageable: the copies
  /// return once done), then the stamps into KeyFrame::touched. The stamp
  /// tiles are KeyFrame's (32 x 32 subpixels).
  void downloadKeys(const FramePlan& plan, KeyFrame& out) {
    static_assert(KeyFrame::kTileSize == 1 << kTileShift);
    PBVR_CUDA_CHECK(cudaMemcpyAsync(out.keys.data(), keys_.data(),
                                    plan.subpixelCount() * sizeof(std::uint64_t),
                                    cudaMemcpyDeviceToHost, stream()));
    std::vector<std::uint32_t> stamps(tileCount(plan));
    PBVR_CUDA_CHECK(cudaMemcpyAsync(stamps.data(), tileStamps_.data(),
                                    stamps.size() * sizeof(std::uint32_t), cudaMemcpyDeviceToHost,
                                    stream()));
    PBVR_CUDA_CHECK(cudaStreamSynchronize(stream()));
    for (std::size_t t = 0; t < stamps.size(); ++t) out.touched[t] = stamps[t] == tileStamp_;
  }

  /// The keys into the image (unfiltered, with the Gaussian), and the totals
  /// to the host. Returns what it leaves in the image.
  WrittenImage superimpose(const FramePlan& plan, const TfView& tf, const TileMarks& marks) {
    SuperimposeView view = plan.superimpose;
    view.tf = tf;
    const WrittenImage written{plan.gaussian ? unfiltered_.data() : image_.data(),
                               plan.width,
                               plan.height,
                               plan.level,
                               emptyPixel(view),
                               tileStamp_};
    const bool keepEmpty = written_.precedes(written);
    superimposeKernel<<<imageGrid(plan), imageBlock(), 0, stream()>>>(
        keys_.data(), view, marks, keepEmpty, written.target, totals_.data(), countPair_,
        hostTotals_.device());
    PBVR_CUDA_CHECK(cudaGetLastError());
    return written;
  }

  void gaussian(const FramePlan& plan) {
    gaussianKernel<<<imageGrid(plan), imageBlock(), 0, stream()>>>(unfiltered_.data(), plan.width,
                                                                   plan.height, image_.data());
    PBVR_CUDA_CHECK(cudaGetLastError());
  }

  /// The image into pinned host memory, when the frame hands it to the host.
  /// Returns whether it enqueued the copy.
  bool download(const FramePlan& plan) {
    if (!plan.imageOnHost) return false;
    PBVR_CUDA_CHECK(cudaMemcpyAsync(hostImage_.data(), image_.data(),
                                    pixelCount(plan) * sizeof(Rgba), cudaMemcpyDeviceToHost,
                                    stream()));
    return true;
  }

  // --- After the stream has synchronized ---

  /// What the frame leaves for the next ones. Throws when the counts
  /// overflowed, which are then kept for none.
  void frameCompleted(const FramePlan& plan, const BoundInputs& inputs, const BudgetHeld& held,
                      const WrittenImage& written, const SlotCounter& counter, std::int64_t cells) {
    emptyKeys_ = plan.subpixelCount();
    written_ = written;
    countersEmptied_ = true;
    if (!held.bounds) cache_.boundsMade(inputs);
    if (!held.means) {
      cache_.meansMade(plan.particleBudget, DomainKey::of(plan));
      hostLiveCount_ = static_cast<std::int64_t>(hostTotals_.host()[kLiveCount]);
    }
    if (hostTotals_.host()[countWords(countPair_) + kCountsOverflowed] != 0)  // counts not kept
      throw InvalidArgumentError(
          "the frame draws more than 2^" + std::to_string(counter.candidateBits) +
          " candidates, more than the CUDA backend can lay out for a mesh of " +
          std::to_string(cells) + " cells; lower the particle budget or the density");
    if (!held.counts) cache_.countsMade(plan.seed, plan.particleBudget);
  }

  /// Copies the image from pinned memory into frame.image and returns the
  /// copy's milliseconds, or leaves it on the device (Frame::devicePixels).
  double deliverImage(const FramePlan& plan, Frame& frame) {
    if (!plan.imageOnHost) {
      frame.devicePixels = image_.data();
      return 0.0;
    }
    // One host thread copies about 10 GB/s, which for a 1200x800 float image
    // costs more than the whole GPU frame; several threads share the copy.
    const auto copyStart = std::chrono::steady_clock::now();
    const Rgba* source = hostImage_.data();
    Rgba* destination = frame.image.pixels.data();
    parallelFor(std::min(kCopyThreads, resolveThreadCount(0)),
                static_cast<std::int64_t>(pixelCount(plan)), 1 << 16,
                [&](std::int64_t begin, std::int64_t end) {
                  std::copy(source + begin, source + end, destination + begin);
                });
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - copyStart)
        .count();
  }

  /// The frame's counts, from the totals superimpose handed to the host.
  void reportTotals(const FramePlan& plan, const BudgetHeld& held, FrameStats& stats) const {
    const std::uint64_t* totals = hostTotals_.host();
    stats.budgetReused = held.counts;
    stats.particlesGenerated = totals[kGenerated];
    stats.particlesEmitted = totals[kEmitted];
    stats.particlesProjected = totals[kProjected];
    stats.particlesCulled = totals[kCulled];
    stats.expectedCandidates = fixedTotal(totals[kBoundSum], totals[kBoundSum + 1]);
    stats.densityScale = plan.density == kOpacityDensity
                             ? budgetScale(stats.expectedCandidates, plan.particleBudget)
                             : 1.0;
  }

  // --- Helpers ---

  int blocksFor(std::int64_t n) const {
    const std::int64_t blocks = (n + kBlock - 1) / kBlock;
    return static_cast<int>(
        std::min<std::int64_t>(std::max<std::int64_t>(blocks, 1), persistentBlocks()));
  }
  int persistentBlocks() const { return properties_.multiProcessorCount * 8; }
  static std::size_t pixelCount(const FramePlan& plan) {
    return static_cast<std::size_t>(plan.width) * plan.height;
  }
  static dim3 imageBlock() { return dim3(16, 16); }
  static dim3 imageGrid(const FramePlan& plan) {
    return dim3((plan.width + 15) / 16, (plan.height + 15) / 16);
  }
  static int tilesX(const FramePlan& plan) {
    return ((plan.width * plan.level - 1) >> kTileShift) + 1;
  }
  static std::size_t tileCount(const FramePlan& plan) {
    return static_cast<std::size_t>(tilesX(plan)) *
           static_cast<std::size_t>(((plan.height * plan.level - 1) >> kTileShift) + 1);
  }
  unsigned long long* countWordsInUse() { return totals_.data() + countWords(countPair_); }

  template <typename T>
  void copyToDevice(DeviceBuffer<T>& buffer, std::span<const T> values) {
    buffer.reserve(values.size());
    PBVR_CUDA_CHECK(cudaMemcpyAsync(buffer.data(), values.data(), values.size() * sizeof(T),
                                    cudaMemcpyHostToDevice, stream()));
    bytesUploaded_ += values.size() * sizeof(T);
  }

  int device_ = 0;
  cudaDeviceProp properties_{};
  int generateBlocks_[3][2] = {};  // per mode: as many as are resident at once
  std::uint64_t uploadedScene_ = 0;
  cudaStream_t external_ = nullptr;
  cudaStream_t stream() const { return external_ != nullptr ? external_ : stream_.get(); }
  // The frame begin() enqueued and complete() has not finished.
  struct Pending {
    Pending(const FramePlan& frame, const StageEvents& events, cudaStream_t stream)
        : plan(frame), stages(frame.stageTimes, events, stream) {}
    FramePlan plan;
    StageTimer stages;
    BoundInputs inputs{};
    BudgetHeld held{};
    SlotCounter counter{};
    WrittenImage written{};
    std::int64_t cells = 0;
  };
  std::optional<Pending> pending_;
  Frame* pendingFrame_ = nullptr;
  KeyFrame* keysTarget_ = nullptr;   // renderKeys' frame, while it runs
  CudaEvent done_;                   // recorded after the frame's last stage
  std::uint64_t uploadedMesh_ = 0;   // the meshId whose arrays px_ .. volume_ hold
  std::uint64_t bytesUploaded_ = 0;  // by the frame in progress
  DeviceBuffer<float> px_, py_, pz_, scalar_;
  // What the kernels read: the buffers above (uploaded) or a device scene's arrays.
  struct Inputs {
    const float *px = nullptr, *py = nullptr, *pz = nullptr;
    const std::int32_t* tets = nullptr;
    const float* scalar = nullptr;
    const double* volume = nullptr;
    const std::int64_t* cellIds = nullptr;  // SceneView::cellIds
    std::int64_t firstCellId = 0;
  } in_;
  DeviceBuffer<std::int32_t> tets_;
  DeviceBuffer<std::int64_t> cellIds_;  // a subdomain's global cell ids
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
  // Members are released in reverse: the events, the pinned memory and the
  // stream before the device buffers.
  CudaStream stream_;
  MappedHostArray<std::uint64_t> hostTotals_;  // the frame's totals, mapped
  PinnedBuffer<Rgba> hostImage_;               // the download's target
  StageEvents events_;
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

PointerMemory pointerMemory(const void* pointer, int* device) {
  if (pointer == nullptr || cudaDeviceCount() <= 0) return PointerMemory::Host;
  cudaPointerAttributes attributes{};
  if (cudaPointerGetAttributes(&attributes, pointer) != cudaSuccess) {
    cudaGetLastError();  // memory CUDA does not know: host
    return PointerMemory::Host;
  }
  if (device != nullptr) *device = attributes.device;
  return attributes.type == cudaMemoryTypeDevice || attributes.type == cudaMemoryTypeManaged
             ? PointerMemory::Device
             : PointerMemory::Host;
}

int currentCudaDevice() {
  int device = 0;
  PBVR_CUDA_CHECK(cudaGetDevice(&device));
  return device;
}

void setCudaDevice(int device) {
  PBVR_CUDA_CHECK(cudaSetDevice(device));
}

void copyFromDevice(const Rgba* device, std::size_t count, Rgba* host) {
  PBVR_CUDA_CHECK(cudaMemcpy(host, device, count * sizeof(Rgba), cudaMemcpyDeviceToHost));
}

std::unique_ptr<Backend> makeCudaBackend(void* stream) {
  if (cudaDeviceCount() <= 0)
    throw BackendUnavailableError("the CUDA backend is not available: no CUDA device was found");
  return std::make_unique<CudaBackend>(static_cast<cudaStream_t>(stream));
}

}  // namespace pbvr::detail
