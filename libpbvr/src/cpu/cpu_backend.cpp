// pbvr: the CPU backend: the core functions launched over threads.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "backend.hpp"
#include "core/budget.hpp"
#include "core/key.hpp"
#include "core/particle.hpp"
#include "core/superimpose.hpp"
#include "cpu/parallel_for.hpp"
#include "cpu/system_memory.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {
namespace {

/// Atomic minimum on a plain uint64 (C++20 atomic_ref; no fetch_min before C++26).
inline void atomicMin(std::uint64_t& target, std::uint64_t value) {
  std::atomic_ref<std::uint64_t> slot(target);
  std::uint64_t current = slot.load(std::memory_order_relaxed);
  while (value < current &&
         !slot.compare_exchange_weak(current, value, std::memory_order_relaxed)) {
  }
}

class StageTimer {
 public:
  explicit StageTimer(FrameStats& stats) : stats_(stats), last_(Clock::now()) {}
  void lap(const char* stage) {
    const auto now = Clock::now();
    stats_.stageMs.emplace_back(stage,
                                std::chrono::duration<double, std::milli>(now - last_).count());
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  FrameStats& stats_;
  Clock::time_point last_;
};

class CpuBackend final : public Backend {
 public:
  BackendKind kind() const override { return BackendKind::Cpu; }

  void render(const Scene& scene, const FramePlan& plan, Frame& frame) override {
    const int threads = resolveThreadCount(plan.threads);
    frame.stats.device = std::to_string(threads) + " CPU threads";
    StageTimer timer(frame.stats);
    const std::int64_t cells = scene.cellCount();
    const TfView tf = plan.tfView(plan.tfTable->data());

    if (plan.classification == kPre) {
      vertexColor_.resize(scene.scalar().size());
      parallelFor(threads, scene.pointCount(), 16384, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t p = begin; p < end; ++p)
          vertexColor_[p] = classifyVertex(tf, scene.scalar()[p]);
      });
      timer.lap("classify");
    }

    const ParticleFrame particleFrame{plan.seed, tf, plan.projection, plan.classification,
                                      plan.density};
    counts_.resize(static_cast<std::size_t>(cells));
    if (plan.density == kOpacityDensity)
      opacityBudget(scene, plan, particleFrame, threads, frame.stats);
    else
      paperBudget(scene, plan, threads, frame.stats);
    timer.lap("budget");

    const std::uint64_t subpixels = plan.subpixelCount();
    if (subpixels > keyCapacity_) {
      // Checked against physical memory first: with overcommit, an allocation
      // far beyond it can succeed and the process be killed while clearing.
      const std::uint64_t keyBytes = subpixels * sizeof(std::uint64_t);
      const std::uint64_t imageBytes = frame.image.pixels.size() * sizeof(Rgba);
      const std::uint64_t physical = physicalMemoryBytes();
      const std::string estimate =
          "the subpixel buffer needs " + std::to_string(keyBytes >> 20) + " MiB of host memory";
      if (physical > 0 && keyBytes + imageBytes > physical)
        throw OutOfMemoryError(estimate + ", more than the machine's " +
                               std::to_string(physical >> 20) +
                               " MiB; lower the image size or the subpixel level");
      // Default-initialised (no zero fill): the clear below writes every key.
      keys_.reset();
      keyCapacity_ = 0;
      try {
        keys_.reset(new std::uint64_t[subpixels]);
      } catch (const std::bad_alloc&) {
        throw OutOfMemoryError(estimate +
                               ", which could not be allocated; lower the image size or the "
                               "subpixel level");
      }
      keyCapacity_ = subpixels;
    }
    std::uint64_t* keys = keys_.get();
    parallelFor(threads, static_cast<std::int64_t>(subpixels), 1 << 20,
                [&](std::int64_t begin, std::int64_t end) {
                  std::fill(keys + begin, keys + end, kEmptyKey);
                });
    timer.lap("clear");

    const SceneView view{scene.px().data(),   scene.py().data(),     scene.pz().data(),
                         scene.tets().data(), scene.scalar().data(), vertexColor_.data(),
                         cellBound_.data(),   scene.cellCount()};
    std::atomic<std::uint64_t> generated{0}, emitted{0}, projected{0};
    parallelFor(threads, cells, 256, [&](std::int64_t begin, std::int64_t end) {
      std::uint64_t localGenerated = 0, localEmitted = 0, localProjected = 0;
      for (std::int64_t c = begin; c < end; ++c) {
        const std::uint64_t count = counts_[c];
        if (count == 0) continue;
        const CellData cell = loadCell(view, c, plan.classification, plan.density);
        for (std::uint64_t k = 0; k < count; ++k) {
          const ParticleResult p =
              sampleParticle(cell, particleFrame, static_cast<std::uint64_t>(c), k);
          localEmitted += p.emitted;
          if (!p.inView) continue;
          ++localProjected;
          atomicMin(keys[p.subpixel], p.key);
        }
        localGenerated += count;
      }
      generated += localGenerated;
      emitted += localEmitted;
      projected += localProjected;
    });
    frame.stats.particlesGenerated = generated;
    frame.stats.particlesEmitted = emitted;
    frame.stats.particlesProjected = projected;
    timer.lap("generate");

    SuperimposeView superimpose = plan.superimpose;
    superimpose.tf = tf;
    Image& image = frame.image;
    std::vector<Rgba>& target = plan.gaussian ? unfiltered_ : image.pixels;
    target.resize(image.pixels.size());
    parallelFor(threads, plan.height, 8, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t y = begin; y < end; ++y)
        for (int x = 0; x < plan.width; ++x)
          target[static_cast<std::size_t>(y) * plan.width + x] =
              superimposePixel(keys, superimpose, x, static_cast<int>(y));
    });
    timer.lap("superimpose");

    if (plan.gaussian) {
      parallelFor(threads, plan.height, 8, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t y = begin; y < end; ++y)
          for (int x = 0; x < plan.width; ++x)
            image.pixels[static_cast<std::size_t>(y) * plan.width + x] =
                gaussianPixel(unfiltered_.data(), plan.width, plan.height, x, static_cast<int>(y));
      });
      timer.lap("gaussian");
    }
  }

 private:
  void paperBudget(const Scene& scene, const FramePlan& plan, int threads, FrameStats& stats) {
    const double* volume = scene.cellVolume().data();
    parallelFor(threads, scene.cellCount(), 4096, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t c = begin; c < end; ++c)
        counts_[c] = cellParticleCount(volume[c] * plan.particlesPerVolume, plan.seed,
                                       static_cast<std::uint64_t>(c));
    });
    stats.expectedCandidates = static_cast<double>(plan.particleBudget);
  }

  // Bounds, their exact fixed-point sum (so the budget scale does not depend
  // on the thread count), then Poisson counts.
  void opacityBudget(const Scene& scene, const FramePlan& plan, const ParticleFrame& particleFrame,
                     int threads, FrameStats& stats) {
    const std::int64_t cells = scene.cellCount();
    cellBound_.resize(static_cast<std::size_t>(cells));
    const SceneView view{
        scene.px().data(),     scene.py().data(),   scene.pz().data(), scene.tets().data(),
        scene.scalar().data(), vertexColor_.data(), nullptr,           cells};
    const double* volume = scene.cellVolume().data();
    std::mutex sumMutex;
    Sum128 sum;
    parallelFor(threads, cells, 4096, [&](std::int64_t begin, std::int64_t end) {
      Sum128 local;
      for (std::int64_t c = begin; c < end; ++c) {
        const double bound = volume[c] > 0.0 ? opacityCellBound(view, c, particleFrame) : 0.0;
        cellBound_[c] = bound;
        local.add(fixedMean(opacityCellMean(volume[c], bound, plan.candidatesPerBoundVolume)));
      }
      const std::lock_guard<std::mutex> lock(sumMutex);
      sum.add(local);
    });
    const double total = fixedTotal(sum.hi, sum.lo);
    const double scale = budgetScale(total, plan.particleBudget);
    parallelFor(threads, cells, 4096, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t c = begin; c < end; ++c)
        counts_[c] = poissonCount(
            opacityCellMean(volume[c], cellBound_[c], plan.candidatesPerBoundVolume) * scale,
            plan.seed, static_cast<std::uint64_t>(c));
    });
    stats.expectedCandidates = total;
    stats.densityScale = scale;
  }

  // Kept between frames so that a steady stream of frames does not reallocate.
  std::vector<std::uint64_t> counts_;
  std::vector<double> cellBound_;
  std::vector<Rgba> vertexColor_;
  std::unique_ptr<std::uint64_t[]> keys_;
  std::uint64_t keyCapacity_ = 0;
  std::vector<Rgba> unfiltered_;
};

}  // namespace

std::unique_ptr<Backend> makeCpuBackend() {
  return std::make_unique<CpuBackend>();
}

}  // namespace pbvr::detail
