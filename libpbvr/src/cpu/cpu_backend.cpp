// pbvr: the CPU backend: the core functions launched over threads.
//
// Generation runs over candidates, not cells (a cell's candidates may be
// split between threads), and bins each projected particle by screen tile;
// resolving clears, min-reduces and superimposes one tile per thread
// (cpu/tile_bins.hpp). A frame with more candidates than a pass may bin runs
// several passes, each over the next range of them.
#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "backend.hpp"
#include "budget_inputs.hpp"
#include "core/budget.hpp"
#include "core/key.hpp"
#include "core/particle.hpp"
#include "core/superimpose.hpp"
#include "cpu/cell_bounds.hpp"
#include "cpu/host_buffer.hpp"
#include "cpu/parallel_for.hpp"
#include "cpu/simd_sampling.hpp"
#include "cpu/system_memory.hpp"
#include "cpu/tile_bins.hpp"
#include "huge_pages.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

// Candidates per generation chunk: about a millisecond of work, so that the
// dynamic schedule balances cells whose counts differ by orders of magnitude.
constexpr std::int64_t kGenerateGrain = 1 << 14;
// Candidates binned per pass at most (12 bytes each: 192 MiB of bins), and at
// most an eighth of the machine's memory; more make several passes.
constexpr std::uint64_t kMaxPassCandidates = 1ull << 24;
constexpr std::uint64_t kMinPassCandidates = 1ull << 20;

std::uint64_t defaultPassCandidates() {
  const std::uint64_t share = physicalMemoryBytes() / 8 / 12;
  return share == 0 ? kMaxPassCandidates
                    : std::clamp(share, kMinPassCandidates, kMaxPassCandidates);
}

/// The check of decision 11 (docs/architecture.md): with overcommit, an
/// allocation far beyond physical memory can succeed and the process be
/// killed while it is first written.
void requireHostMemory(std::uint64_t keyBytes, std::uint64_t binBytes, std::uint64_t imageBytes) {
  const std::uint64_t physical = physicalMemoryBytes();
  if (physical > 0 && keyBytes + binBytes + imageBytes > physical)
    throw OutOfMemoryError("the subpixel buffer (" + std::to_string(keyBytes >> 20) +
                           " MiB) and its tile bins (" + std::to_string(binBytes >> 20) +
                           " MiB) need more than the machine's " + std::to_string(physical >> 20) +
                           " MiB of host memory; lower the image size or the subpixel level");
}

class StageTimer {
 public:
  /// `enabled` false (RenderSettings::stageTimes): laps record nothing.
  StageTimer(FrameStats& stats, bool enabled)
      : stats_(stats), enabled_(enabled), last_(Clock::now()) {}
  /// Adds the time since the last lap to `stage` (a stage repeated by passes
  /// keeps one entry).
  void lap(const char* stage) {
    if (!enabled_) return;
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    for (auto& [name, total] : stats_.stageMs)
      if (name == stage) {
        total += ms;
        return;
      }
    stats_.stageMs.emplace_back(stage, ms);
  }

 private:
  using Clock = std::chrono::steady_clock;
  FrameStats& stats_;
  bool enabled_;
  Clock::time_point last_;
};

class CpuBackend final : public Backend {
 public:
  CpuBackend(std::uint64_t passCandidates, SimdIsa isa)
      : passCandidates_(passCandidates > 0 ? passCandidates : defaultPassCandidates()), isa_(isa) {
    if (!cpuRunsSimdIsa(isa))
      throw InvalidArgumentError(std::string("this CPU does not run ") + simdIsaName(isa) +
                                 " instructions");
  }

  BackendKind kind() const override { return BackendKind::Cpu; }

  /// The full-frame subpixel buffer and the image, before either is
  /// allocated; reserveBuffers adds the tile bins once the budget is known.
  void checkFrameMemory(const FramePlan& plan, std::uint64_t hostImageBytes) const override {
    requireHostMemory(plan.subpixelCount() * sizeof(std::uint64_t), 0, hostImageBytes);
  }

  void render(const Scene& scene, const FramePlan& plan, Frame& frame) override {
    run(scene, plan, frame.stats, &frame.image, nullptr);
  }

  void renderKeys(const Scene& scene, const FramePlan& plan, KeyFrame& keys) override {
    run(scene, plan, keys.stats, nullptr, &keys);
  }

  /// The bounds stay for the frame that follows (budget_inputs.hpp).
  Sum128 expectedCandidateSum(const Scene& scene, const FramePlan& plan) override {
    const int threads = resolveThreadCount(plan.threads);
    const TfView tf = plan.tfView(plan.tfTable->data());
    if (plan.classification == kPre) classifyVertices(scene, tf, threads);
    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    bounds_.update(scene, plan, particleFrame, vertexColor_.data(), threads,
                   BoundInputs::of(scene, plan), cache_);
    return bounds_.candidateSum();
  }

 private:
  /// A frame into `image` (render) or, with `keysOut`, its keys (renderKeys).
  void run(const Scene& scene, const FramePlan& plan, FrameStats& stats, Image* image,
           KeyFrame* keysOut) {
    const int threads = resolveThreadCount(plan.threads);
    stats.device = std::to_string(threads) + " CPU threads";
    StageTimer timer(stats, plan.stageTimes);
    const std::int64_t cells = scene.cellCount();
    const TfView tf = plan.tfView(plan.tfTable->data());

    if (plan.classification == kPre) {
      classifyVertices(scene, tf, threads);
      timer.lap("classify");
    }

    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    budget(scene, plan, particleFrame, threads, stats);
    timer.lap("budget");

    const std::uint64_t candidates = firstCandidate_[static_cast<std::uint64_t>(cells)];
    const std::uint64_t perPass = std::max<std::uint64_t>(std::min(candidates, passCandidates_), 1);
    const std::uint64_t passes = std::max<std::uint64_t>((candidates + perPass - 1) / perPass, 1);
    const int writers =
        std::max(workerCount(threads, static_cast<std::int64_t>(perPass), kGenerateGrain), 1);
    const TileLayout layout =
        planTiles(plan.projection.widthSub, plan.projection.heightSub, plan.level, writers);
    reserveBuffers(layout, writers, threads, passes, perPass,
                   image != nullptr ? image->pixels.size() : 0, keysOut == nullptr);

    SceneView view{scene.px().data(),   scene.py().data(),     scene.pz().data(),
                   scene.tets().data(), scene.scalar().data(), vertexColor_.data(),
                   bounds_.bounds(),    scene.cellCount()};
    view.cellIds = scene.cellIds().empty() ? nullptr : scene.cellIds().data();
    view.firstCellId = scene.firstCellId();
    SuperimposeView superimpose = plan.superimpose;
    superimpose.tf = tf;
    std::vector<Rgba>& target = plan.gaussian || image == nullptr ? unfiltered_ : image->pixels;
    if (image != nullptr) resizeRewritten(target, image->pixels.size());
    std::atomic<std::uint64_t> emitted{0}, projected{0}, culled{0};
    for (std::uint64_t pass = 0; pass < passes; ++pass) {
      const std::uint64_t begin = pass * perPass;
      const std::uint64_t end = std::min(candidates, begin + perPass);
      bins_.prepare(layout, writers, perPass);
      parallelForWorkers(
          threads, static_cast<std::int64_t>(end - begin), kGenerateGrain,
          [&](int worker, std::int64_t chunkBegin, std::int64_t chunkEnd) {
            Counters chunk;
            generate(view, particleFrame, begin + static_cast<std::uint64_t>(chunkBegin),
                     begin + static_cast<std::uint64_t>(chunkEnd), bins_.writer(worker), chunk);
            emitted += chunk.emitted;
            projected += chunk.projected;
            culled += chunk.culled;
          });
      bins_.seal();
      timer.lap("generate");
      if (keysOut != nullptr)
        resolveKeys(layout, threads, pass == 0, pass + 1 == passes, *keysOut);
      else
        resolve(plan, layout, superimpose, threads, pass == 0, pass + 1 == passes, target);
      timer.lap("resolve");
    }
    stats.particlesGenerated = candidates;
    stats.particlesEmitted = emitted;
    stats.particlesProjected = projected;
    stats.particlesCulled = culled;

    if (plan.gaussian && image != nullptr) {
      parallelFor(threads, plan.height, 8, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t y = begin; y < end; ++y)
          for (int x = 0; x < plan.width; ++x)
            image->pixels[static_cast<std::size_t>(y) * plan.width + x] =
                gaussianPixel(unfiltered_.data(), plan.width, plan.height, x, static_cast<int>(y));
      });
      timer.lap("gaussian");
    }
  }

  void classifyVertices(const Scene& scene, const TfView& tf, int threads) {
    vertexColor_.resize(scene.scalar().size());
    parallelFor(threads, scene.pointCount(), 16384, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t p = begin; p < end; ++p)
        vertexColor_[p] = classifyVertex(tf, scene.scalar()[p]);
    });
  }

  struct Counters {
    std::uint64_t emitted = 0, projected = 0, culled = 0;
  };

  /// Candidates [begin, end) of the frame: sampled, and the projected ones binned.
  void generate(const SceneView& view, const ParticleFrame& particleFrame, std::uint64_t begin,
                std::uint64_t end, TileBins::Writer& writer, Counters& counters) const {
    using Generate = void (CpuBackend::*)(const SceneView&, const ParticleFrame&, std::uint64_t,
                                          std::uint64_t, TileBins::Writer&, Counters&) const;
    static constexpr Generate kGenerate[3][2] = {
        {&CpuBackend::generateFor<kPost, kPaperDensity>,
         &CpuBackend::generateFor<kPost, kOpacityDensity>},
        {&CpuBackend::generateFor<kPre, kPaperDensity>,
         &CpuBackend::generateFor<kPre, kOpacityDensity>},
        {&CpuBackend::generateFor<kPixel, kPaperDensity>,
         &CpuBackend::generateFor<kPixel, kOpacityDensity>}};
    (this->*kGenerate[particleFrame.classification][particleFrame.density])(
        view, particleFrame, begin, end, writer, counters);
  }

  // One instance per mode: with the modes constant, the branches on them in
  // sampleParticle fold away (10% of paper mode's generate time).
  template <ClassificationMode Classification, DensityMode Density>
  void generateFor(const SceneView& view, const ParticleFrame& anyMode, std::uint64_t begin,
                   std::uint64_t end, TileBins::Writer& writer, Counters& counters) const {
    ParticleFrame particleFrame = anyMode;
    particleFrame.classification = Classification;
    particleFrame.density = Density;
    // The batched sampler where the ISA and mode have one: the same results, bit for bit.
    const BatchSampler batched = batchSamplerFor(isa_, Classification, Density);
    CellSlots slots;
    CandidateLanes lanes;
    LaneResults results;
    auto flush = [&] {
      if (lanes.count > 0) {
        batched(slots, lanes, particleFrame, results);
        counters.emitted += static_cast<std::uint64_t>(std::popcount(results.emitted));
        for (std::uint32_t inView = results.inView; inView != 0; inView &= inView - 1) {
          const int lane = std::countr_zero(inView);
          ++counters.projected;
          writer.push(results.subpixel[lane], results.key[lane]);
        }
      }
      slots.count = 0;
      lanes.count = 0;
    };
    const std::uint64_t* first = firstCandidate_.data();
    const std::int64_t cells = view.cellCount;
    // The cell that holds candidate `begin`: the last one starting at or before it.
    std::int64_t c = std::upper_bound(first, first + cells + 1, begin) - first - 1;
    for (std::uint64_t g = begin; g < end; ++c) {
      if (first[c + 1] == first[c]) continue;
      const CellData cell = loadCell(view, c, Classification);
      const std::uint64_t last = std::min(first[c + 1], end) - first[c];
      if (cellCulled(cell, particleFrame)) {
        counters.culled += first[c] + last - g;
        g = first[c] + last;
        continue;
      }
      if (batched != nullptr) {
        // Candidates of consecutive cells share batches.
        std::uint64_t k = g - first[c];
        const std::uint64_t id = globalCellId(view, c);
        int slot = slots.add(cell, id, Classification);
        while (k < last) {
          if (lanes.count == kSimdLanes) {
            flush();
            slot = slots.add(cell, id, Classification);
          }
          const std::uint64_t n = std::min<std::uint64_t>(
              last - k, static_cast<std::uint64_t>(kSimdLanes - lanes.count));
          for (std::uint64_t i = 0; i < n; ++i, ++lanes.count) {
            lanes.slot[lanes.count] = slot;
            lanes.index[lanes.count] = k + i;
          }
          k += n;
        }
        if (slots.count == kSimdLanes || lanes.count == kSimdLanes) flush();
        g = first[c] + last;
        continue;
      }
      for (std::uint64_t k = g - first[c]; k < last; ++k) {
        const ParticleResult p = sampleParticle(cell, particleFrame, globalCellId(view, c), k);
        counters.emitted += p.emitted;
        if (!p.inView) continue;
        ++counters.projected;
        writer.push(p.subpixel, p.key);
      }
      g = first[c] + last;
    }
    if (batched != nullptr) flush();
  }

  /// Per tile: clears its keys (first pass), reduces its bin into them and
  /// superimposes its pixel rows (last pass). A single-pass frame keeps each
  /// tile's keys in its worker's scratch tile, which stays in L2, and never
  /// touches the full-frame buffer; several passes accumulate their minima in
  /// the full-frame buffer. A tile holds whole pixel rows (rowsPerTile is a
  /// multiple of l), so superimposing tile-local rows from the tile's keys
  /// reads the same keys as from the full frame.
  void resolve(const FramePlan& plan, const TileLayout& layout, const SuperimposeView& superimpose,
               int threads, bool firstPass, bool lastPass, std::vector<Rgba>& target) {
    const bool scratch = firstPass && lastPass;
    const std::uint64_t pixelRowsPerTile =
        layout.rowsPerTile / static_cast<std::uint64_t>(plan.level);
    const Rgba empty = emptyPixel(superimpose);
    parallelForWorkers(
        threads, static_cast<std::int64_t>(layout.tileCount), 1,
        [&](int worker, std::int64_t begin, std::int64_t end) {
          for (std::int64_t tile = begin; tile < end; ++tile) {
            const std::uint64_t rowBegin = static_cast<std::uint64_t>(tile) * pixelRowsPerTile;
            const std::uint64_t rowEnd = std::min<std::uint64_t>(
                rowBegin + pixelRowsPerTile, static_cast<std::uint64_t>(plan.height));
            if (scratch && bins_.tileEmpty(static_cast<std::uint64_t>(tile))) {
              // No particle in the tile: its pixels are all the empty pixel,
              // without clearing or reading its keys (a sparse TF leaves most
              // tiles so).
              std::fill(target.begin() + static_cast<std::ptrdiff_t>(rowBegin * plan.width),
                        target.begin() + static_cast<std::ptrdiff_t>(rowEnd * plan.width), empty);
              continue;
            }
            const std::uint64_t offset = static_cast<std::uint64_t>(tile) * layout.subpixelsPerTile;
            std::uint64_t* tileKeys =
                scratch
                    ? scratch_.data() + static_cast<std::uint64_t>(worker) * layout.subpixelsPerTile
                    : keys_.data() + offset;
            if (firstPass)
              std::fill(tileKeys,
                        tileKeys + std::min(layout.subpixelsPerTile, layout.subpixels - offset),
                        kEmptyKey);
            bins_.reduceInto(static_cast<std::uint64_t>(tile), tileKeys);
            if (!lastPass) continue;
            for (std::uint64_t y = rowBegin; y < rowEnd; ++y)
              for (int x = 0; x < plan.width; ++x)
                target[y * static_cast<std::uint64_t>(plan.width) + static_cast<std::uint64_t>(x)] =
                    superimposePixel(tileKeys, superimpose, x, static_cast<int>(y - rowBegin));
          }
        });
  }

  /// resolve for renderKeys: the tiles' minima straight into `out.keys`
  /// (the full frame), and on the last pass the marks of out.touched.
  void resolveKeys(const TileLayout& layout, int threads, bool firstPass, bool lastPass,
                   KeyFrame& out) {
    const bool onePass = firstPass && lastPass;
    parallelFor(threads, static_cast<std::int64_t>(layout.tileCount), 1,
                [&](std::int64_t begin, std::int64_t end) {
                  for (std::int64_t tile = begin; tile < end; ++tile) {
                    const std::uint64_t offset =
                        static_cast<std::uint64_t>(tile) * layout.subpixelsPerTile;
                    std::uint64_t* tileKeys = out.keys.data() + offset;
                    const std::uint64_t count =
                        std::min(layout.subpixelsPerTile, layout.subpixels - offset);
                    if (firstPass) std::fill(tileKeys, tileKeys + count, kEmptyKey);
                    if (onePass && bins_.tileEmpty(static_cast<std::uint64_t>(tile))) continue;
                    bins_.reduceInto(static_cast<std::uint64_t>(tile), tileKeys);
                    if (lastPass) markTouched(out, offset, count);
                  }
                });
  }

  /// Marks the KeyFrame tiles that keys [offset, offset + count) of the
  /// full frame reach into. Bands of two workers may share a KeyFrame tile:
  /// the marks are relaxed atomic stores of the same value.
  static void markTouched(KeyFrame& out, std::uint64_t offset, std::uint64_t count) {
    const auto rowLength = static_cast<std::uint64_t>(out.widthSub());
    const std::uint64_t tile = KeyFrame::kTileSize;
    for (std::uint64_t row = offset / rowLength; row < (offset + count) / rowLength; ++row) {
      const std::uint64_t* keys = out.keys.data() + row * rowLength;
      for (std::uint64_t x0 = 0; x0 < rowLength; x0 += tile) {
        std::uint8_t& mark =
            out.touched[(row / tile) * static_cast<std::uint64_t>(out.tilesX()) + x0 / tile];
        if (std::atomic_ref<std::uint8_t>(mark).load(std::memory_order_relaxed) != 0) continue;
        const std::uint64_t x1 = std::min(x0 + tile, rowLength);
        if (std::any_of(keys + x0, keys + x1, [](std::uint64_t key) { return key != kEmptyKey; }))
          std::atomic_ref<std::uint8_t>(mark).store(1, std::memory_order_relaxed);
      }
    }
  }

  /// The subpixel keys (a scratch tile per resolving worker for a
  /// single-pass frame, else the full-frame buffer) and the tile bins, after
  /// checking that they fit the machine: with overcommit, an allocation far
  /// beyond physical memory can succeed and the process be killed while it is
  /// first written.
  /// `ownKeys` false: the keys go to a KeyFrame, which holds them instead.
  void reserveBuffers(const TileLayout& layout, int writers, int threads, std::uint64_t passes,
                      std::uint64_t perPass, std::uint64_t imagePixels, bool ownKeys) {
    const std::uint64_t scratchKeys =
        static_cast<std::uint64_t>(
            std::max(workerCount(threads, static_cast<std::int64_t>(layout.tileCount), 1), 1)) *
        layout.subpixelsPerTile;
    // Checked against the full-frame buffer whatever the pass count, as
    // before: a frame that needs it for two passes should not depend on the
    // pass split to be accepted.
    const std::uint64_t keyBytes = layout.subpixels * sizeof(std::uint64_t);
    const std::uint64_t binBytes = TileBins::bytesFor(layout, writers, perPass);
    requireHostMemory(keyBytes, binBytes, imagePixels * sizeof(Rgba));
    if (!ownKeys) return;
    if (passes > 1)
      keys_.reserve(layout.subpixels, "the subpixel buffer");
    else
      scratch_.reserve(scratchKeys, "the subpixel buffer");
  }

  /// Bounds, means, counts and their prefix sum, each kept while its inputs
  /// stay: a new seed redraws only the counts.
  void budget(const Scene& scene, const FramePlan& plan, const ParticleFrame& particleFrame,
              int threads, FrameStats& stats) {
    const BoundInputs inputs = BoundInputs::of(scene, plan);
    bounds_.update(scene, plan, particleFrame, vertexColor_.data(), threads, inputs, cache_);
    const double total = bounds_.expectedCandidates();
    // A part of a mesh scales by the whole mesh's total, as the whole mesh's frame does.
    const double scale = plan.density == kOpacityDensity
                             ? budgetScale(plan.capTotal(total), plan.particleBudget)
                             : 1.0;
    stats.expectedCandidates = total;
    stats.densityScale = scale;
    const DomainKey domain = DomainKey::of(plan);
    stats.budgetReused = cache_.countsValid(inputs, plan.seed, plan.particleBudget, domain);
    if (stats.budgetReused) return;

    cache_.invalidateCounts();
    const std::int64_t cells = scene.cellCount();
    if (!cache_.meansValid(inputs, plan.particleBudget, domain)) {
      cache_.invalidateMeans();
      means_.reserve(static_cast<std::uint64_t>(cells), "the per-cell means");
      const double* volume = scene.cellVolume().data();
      const double* bound = bounds_.bounds();
      parallelFor(threads, cells, 4096, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t c = begin; c < end; ++c)
          means_[c] =
              cellPoissonMean(cellMean(volume[c], bound[c], plan.candidatesPerBoundVolume), scale);
      });
      cache_.meansMade(plan.particleBudget, domain);
    }
    counts_.reserve(static_cast<std::uint64_t>(cells), "the per-cell counts");
    const std::int64_t* ids = scene.cellIds().empty() ? nullptr : scene.cellIds().data();
    const std::int64_t firstId = scene.firstCellId();
    parallelFor(threads, cells, 4096, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t c = begin; c < end; ++c)
        counts_[c] =
            poissonCount(means_[c], plan.seed,
                         static_cast<std::uint64_t>(ids != nullptr ? ids[c] : firstId + c));
    });
    // Where each cell's candidates start in the frame's sequence of them.
    firstCandidate_.reserve(static_cast<std::uint64_t>(cells) + 1, "the per-cell counts");
    firstCandidate_[0] = 0;
    for (std::int64_t c = 0; c < cells; ++c)
      firstCandidate_[c + 1] = firstCandidate_[c] + counts_[c];
    cache_.countsMade(plan.seed, plan.particleBudget);
  }

  const std::uint64_t passCandidates_;
  const SimdIsa isa_;
  // Kept between frames so that a steady stream of frames does not reallocate.
  HostBuffer<PoissonMean> means_;
  HostBuffer<std::uint64_t> counts_;
  HostBuffer<std::uint64_t> firstCandidate_;  // per cell + 1
  CellBounds bounds_;
  BudgetCache cache_;
  std::vector<Rgba> vertexColor_;
  HostBuffer<std::uint64_t> keys_;     // full frame, for multi-pass frames
  HostBuffer<std::uint64_t> scratch_;  // a tile per resolving worker, for single-pass frames
  TileBins bins_;
  std::vector<Rgba> unfiltered_;
};

}  // namespace

std::unique_ptr<Backend> makeCpuBackend(std::uint64_t passCandidates, SimdIsa isa) {
  return std::make_unique<CpuBackend>(passCandidates, isa);
}

}  // namespace pbvr::detail
