// The CPU backend's batched samplers (cpu/simd_sampling.hpp), each one this
// CPU runs, against the scalar sampleParticle, candidate by candidate and bit
// for bit: emission, visibility, subpixel and key, over random cells, seeds,
// transfer functions, cameras (points in front of, inside, beside and behind
// the frustum, cells cut by the near plane), every classification and both
// density models. The CUDA backend runs the scalar code, so any difference
// would break the CPU-CUDA bit-identity. Also which sampler the dispatcher
// picks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <random>
#include <vector>

#include "backend.hpp"
#include "core/particle.hpp"
#include "core/superimpose.hpp"
#include "cpu/simd_sampling.hpp"
#include "frame_plan.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {

void PrintTo(SimdIsa isa, std::ostream* out);  // names, not bytes, in failures

namespace {

struct Mismatches {
  std::uint64_t candidates = 0, emitted = 0, inView = 0, logarithm = 0, failures = 0;
  std::uint64_t boundary = 0;  // visible channels one ulp from packRgb8's rounding boundary
};

std::vector<Rgba> randomTable(std::mt19937_64& rng, int size, bool opaque) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Rgba> table(static_cast<std::size_t>(size));
  for (Rgba& entry : table) {
    entry = {unit(rng), unit(rng), unit(rng), unit(rng)};
    const float pick = unit(rng);
    if (pick < 0.15f) entry.a = 0.0f;
    if (opaque && pick > 0.7f) entry.a = pick > 0.9f ? 1.0f : 0.999f - 0.01f * unit(rng);
  }
  return table;
}

Camera randomCamera(std::mt19937_64& rng, bool orthographic) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double distance = 2.0 + 3.0 * unit(rng);
  Camera camera =
      Camera::orbit({0.1 * unit(rng), 0.0, -0.1 * unit(rng)}, distance, 360.0 * unit(rng),
                    160.0 * unit(rng) - 80.0, 1.5, 20.0 + 60.0 * unit(rng));
  // Near and far planes through the cloud of cells, so both cut some.
  camera.nearPlane = std::max(0.05, distance - 1.0 - unit(rng));
  camera.farPlane = distance + 0.5 + unit(rng);
  camera.projection = orthographic ? Projection::Orthographic : Projection::Perspective;
  camera.orthoHeight = 1.0 + 2.0 * unit(rng);
  return camera;
}

CellData randomCell(std::mt19937_64& rng, float scalarLo, float scalarHi) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  CellData cell{};
  // Cells from tiny to as large as the view; some beside or behind it.
  const float size = std::pow(10.0f, -3.0f + 3.3f * unit(rng));
  const float centre[3] = {4.0f * unit(rng) - 2.0f, 4.0f * unit(rng) - 2.0f,
                           4.0f * unit(rng) - 2.0f};
  for (int k = 0; k < 4; ++k) {
    cell.x[k] = centre[0] + size * (unit(rng) - 0.5f);
    cell.y[k] = centre[1] + size * (unit(rng) - 0.5f);
    cell.z[k] = centre[2] + size * (unit(rng) - 0.5f);
    cell.scalar[k] = scalarLo + (scalarHi - scalarLo) * unit(rng);
  }
  return cell;
}

/// The smallest float that packRgb8 turns into `level` (1..255): values an
/// ulp or two either side of it round to `level` or to `level - 1`.
float packBoundary(int level) {
  auto channel = [](float v) { return static_cast<int>(packRgb8(v, 0.0f, 0.0f) & 0xffu); };
  float v = (static_cast<float>(level) - 0.5f) / 255.0f;
  while (channel(v) >= level) v = std::nextafter(v, 0.0f);
  while (channel(v) < level) v = std::nextafter(v, 1.0f);
  return v;
}

/// Pre-classification corner colours: the TF at the corners' scalars, as the
/// backend classifies vertices. Every third cell instead gets colours within
/// an ulp of packRgb8's rounding boundaries: interpolated, they round to one
/// level or the next by their last bits, so that a rounding unlike the
/// scalar code's changes the key (elsewhere the 8 bits hide it). Some cells
/// get channels outside [0, 1], and one a NaN, which packRgb8 clamps.
void colourCorners(std::mt19937_64& rng, const TfView& tf, std::size_t c, CellData& cell) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int k = 0; k < 4; ++k) cell.color[k] = classifyVertex(tf, cell.scalar[k]);
  if (c % 3 == 1) {
    const float level[3] = {packBoundary(1 + static_cast<int>(rng() % 255)),
                            packBoundary(1 + static_cast<int>(rng() % 255)),
                            packBoundary(1 + static_cast<int>(rng() % 255))};
    auto nudge = [&](float v) {  // v, or one ulp either side
      const int step = static_cast<int>(rng() % 3) - 1;
      return step == 0 ? v : std::nextafter(v, step < 0 ? 0.0f : 1.0f);
    };
    for (int k = 0; k < 4; ++k)
      cell.color[k] = {nudge(level[0]), nudge(level[1]), nudge(level[2]), cell.color[k].a};
  } else if (c % 13 == 2) {
    for (int k = 0; k < 4; ++k) {
      cell.color[k].r = 3.0f * unit(rng) - 1.0f;
      cell.color[k].b = 3.0f * unit(rng) - 1.0f;
    }
  }
  if (c == 9) cell.color[2].g = std::numeric_limits<float>::quiet_NaN();
}

constexpr float Rgba::*kRgb[3] = {&Rgba::r, &Rgba::g, &Rgba::b};

/// Whether v's channel lies within an ulp of a rounding boundary.
bool besideBoundary(float v) {
  return packRgb8(std::nextafter(v, -1.0f), 0.0f, 0.0f) !=
         packRgb8(std::nextafter(v, 2.0f), 0.0f, 0.0f);
}

struct Candidate {
  const CellData* cell;
  std::uint64_t cellId, index;
};

/// One batch through the sampler, each lane against sampleParticle.
void compareBatch(const std::vector<Candidate>& batch, const ParticleFrame& frame,
                  BatchSampler sampler, Mismatches& m) {
  CellSlots slots;
  CandidateLanes lanes;
  for (const Candidate& c : batch) {
    int slot = -1;  // cells drawn twice share a slot
    for (int s = 0; s < slots.count; ++s)
      if (slots.cellId[s] == c.cellId) slot = s;
    if (slot < 0) slot = slots.add(*c.cell, c.cellId, frame.classification);
    lanes.slot[lanes.count] = slot;
    lanes.index[lanes.count++] = c.index;
  }
  LaneResults results;
  sampler(slots, lanes, frame, results);
  EXPECT_EQ(results.emitted >> lanes.count, 0u) << "bits past the lanes";
  EXPECT_EQ(results.inView >> lanes.count, 0u) << "bits past the lanes";
  for (int i = 0; i < lanes.count; ++i) {
    const CellData& cell = *batch[i].cell;
    const std::uint64_t cellId = batch[i].cellId, index = batch[i].index;
    const ParticleResult p = sampleParticle(cell, frame, cellId, index);
    const bool emitted = (results.emitted >> i) & 1u, inView = (results.inView >> i) & 1u;
    ++m.candidates;
    m.emitted += p.emitted;
    m.inView += p.inView;
    bool same = emitted == p.emitted && inView == p.inView;
    if (same && p.inView) same = results.subpixel[i] == p.subpixel && results.key[i] == p.key;
    if (!same && ++m.failures <= 10)
      ADD_FAILURE() << "cell " << cellId << " candidate " << index << ": batched emitted "
                    << emitted << " inView " << inView << " subpixel " << results.subpixel[i]
                    << " key " << results.key[i] << ", scalar " << p.emitted << " " << p.inView
                    << " " << p.subpixel << " " << p.key;

    const RandomWords r = randomWords(frame.seed, cellId, index, RandomPurpose::Particle);
    const Barycentric w =
        glassnerFold(unitOpenFloat(r.w[0]), unitOpenFloat(r.w[1]), unitOpenFloat(r.w[2]));
    float alpha = lookupTf(frame.tf, weigh(w, cell.scalar)).a;
    if (frame.classification == kPre) {
      const float opacity[4] = {cell.color[0].a, cell.color[1].a, cell.color[2].a, cell.color[3].a};
      alpha = weigh(w, opacity);
      // Count the visible channels whose last bit decides their 8-bit level,
      // to show the comparison saw the roundings.
      for (int channel = 0; channel < 3 && p.inView; ++channel) {
        float v[4];
        for (int k = 0; k < 4; ++k) v[k] = cell.color[k].*kRgb[channel];
        m.boundary += besideBoundary(weigh(w, v));
      }
    }

    // Count the candidates the squeeze leaves to the logarithm, to show the
    // scalar fallback ran (the same arithmetic as keepCandidate's).
    if (frame.density == kOpacityDensity) {
      const float px = weigh(w, cell.x), py = weigh(w, cell.y), pz = weigh(w, cell.z);
      const Projected q = projectPoint(frame.projection, px, py, pz);
      if (!q.inView) continue;
      const ProjectionView& v = frame.projection;
      const float dx = px - v.eye[0], dy = py - v.eye[1], dz = pz - v.eye[2];
      const double z = q.depth;
      const double weight =
          v.orthographic ? 1.0
                         : static_cast<double>(::sqrtf(dx * dx + dy * dy + dz * dz)) / (z * z * z);
      const double threshold = static_cast<double>(unitOpenFloat(r.w[3])) * cell.bound;
      const double a =
          alpha < kMaxCorrectOpacity ? (alpha > 0.0f ? alpha : 0.0f) : kMaxCorrectOpacity;
      m.logarithm += !(threshold < a * weight) && !(threshold * (1.0 - a) >= a * weight);
    }
  }
}

void runModel(DensityMode density, ClassificationMode classification, SimdIsa isa) {
  const BatchSampler sampler = batchSamplerFor(isa, classification, density);
  ASSERT_NE(sampler, nullptr) << "the CPU runs it, but the build has no sampler for it";
  std::mt19937_64 rng(0x5eed + density * 7 + classification);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Mismatches m;
  for (int scene = 0; scene < 24; ++scene) {
    const int sizes[] = {2, 3, 17, 256, 1024};
    const std::vector<Rgba> table =
        randomTable(rng, sizes[scene % 5], density == kOpacityDensity && scene % 2 == 0);
    const float rangeMin = -1.0f + unit(rng), rangeMax = rangeMin + 0.1f + 2.0f * unit(rng);
    const Camera camera = randomCamera(rng, scene % 4 == 3);
    // Some subpixel grids so fine that a float's last bit of sx or sy often
    // decides the subpixel: a rounding that differs from the scalar code's
    // shows there, not only in the key's depth.
    const int fine = scene % 6 == 5 ? 1 << 22 : 0;
    const int widthSub = fine + 64 + static_cast<int>(rng() % 2048),
              heightSub = fine + 64 + static_cast<int>(rng() % 2048);
    ParticleFrame frame{
        rng(), makeTfView(table.data(), static_cast<int>(table.size()), rangeMin, rangeMax),
        makeProjection(camera, widthSub, heightSub), classification, density};
    std::vector<CellData> cells(400);
    std::vector<std::uint64_t> ids(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      CellData& cell = cells[c];
      cell = randomCell(rng, rangeMin - 0.3f, rangeMax + 0.3f);
      if (c == 7) cell.scalar[2] = std::numeric_limits<float>::quiet_NaN();
      if (classification == kPre) colourCorners(rng, frame.tf, c, cell);
      const float maxOpacity = cellMaxOpacity(cell, frame.tf, classification);
      if (density == kPaperDensity) {
        cell.bound = maxOpacity;
      } else {
        const CellInView corners = cellInView(frame.projection, cell.x, cell.y, cell.z);
        cell.bound = cellDensityBound(frame.projection, corners, maxOpacity);
        // A bound of 0 keeps nothing; scale others so the squeeze often fails.
        if (cell.bound == 0.0) cell.bound = 10.0 * unit(rng);
        if (c % 3 == 0) cell.bound *= 0.05 + unit(rng);
      }
      // Cell ids beyond 32 bits.
      ids[c] = c % 5 == 0 ? (std::uint64_t{c} << 33) + 3 : 10000000 * c + rng() % 10000000;
    }
    // Batches as the backend makes them: runs of consecutive candidates of
    // consecutive cells, 1 to 16 lanes, some from a single cell, some
    // crossing 2^32 in the candidate index.
    std::size_t next = 0;
    for (int b = 0; b < 1500; ++b) {
      const int laneCount = 1 + static_cast<int>(rng() % kSimdLanes);
      std::vector<Candidate> batch;
      while (static_cast<int>(batch.size()) < laneCount) {
        const std::size_t c = next++ % cells.size();
        std::uint64_t index = rng() % 5000;
        if (c % 11 == 0) index = (std::uint64_t{1} << 32) - 1 - rng() % 12;
        const int run = 1 + static_cast<int>(rng() % (b % 4 == 0 ? kSimdLanes : 5));
        for (int i = 0; i < run && static_cast<int>(batch.size()) < laneCount; ++i)
          batch.push_back({&cells[c], ids[c], index + static_cast<std::uint64_t>(i)});
      }
      compareBatch(batch, frame, sampler, m);
    }
  }
  EXPECT_EQ(m.failures, 0u) << "of " << m.candidates << " candidates";
  // The comparison covered emitted and rejected, visible and hidden candidates.
  EXPECT_GT(m.candidates, 100000u);
  EXPECT_GT(m.emitted, m.candidates / 50);
  EXPECT_LT(m.emitted, m.candidates);
  EXPECT_GT(m.inView, 0u);
  if (density == kPaperDensity) EXPECT_LT(m.inView, m.emitted);
  if (density == kOpacityDensity) EXPECT_GT(m.logarithm, 20u);
  if (classification == kPre) EXPECT_GT(m.boundary, 10000u);
}

/// Every batched sampler this CPU can run, each called explicitly: the
/// dispatcher picks only one, and a CPU without AVX-512 gets the one below it.
class CpuSimdSampler : public ::testing::TestWithParam<SimdIsa> {
 protected:
  void SetUp() override {
    if (!cpuRunsSimdIsa(GetParam())) GTEST_SKIP() << "this CPU lacks " << simdIsaName(GetParam());
  }
};

TEST_P(CpuSimdSampler, PaperDensityMatchesScalar) {
  runModel(kPaperDensity, kPost, GetParam());
}
TEST_P(CpuSimdSampler, OpacityDensityMatchesScalar) {
  runModel(kOpacityDensity, kPost, GetParam());
}
TEST_P(CpuSimdSampler, PixelClassificationMatchesScalar) {
  runModel(kOpacityDensity, kPixel, GetParam());
}
TEST_P(CpuSimdSampler, PreClassificationPaperDensityMatchesScalar) {
  runModel(kPaperDensity, kPre, GetParam());
}
TEST_P(CpuSimdSampler, PreClassificationOpacityDensityMatchesScalar) {
  runModel(kOpacityDensity, kPre, GetParam());
}

INSTANTIATE_TEST_SUITE_P(CpuSimd, CpuSimdSampler,
                         ::testing::Values(SimdIsa::kAvx512, SimdIsa::kAvx2),
                         [](const ::testing::TestParamInfo<SimdIsa>& info) {
                           return simdIsaName(info.param);
                         });

TEST(CpuSimd, ScalarHasNoBatchedSampler) {
  EXPECT_TRUE(cpuRunsSimdIsa(SimdIsa::kScalar));
  for (const ClassificationMode classification : {kPost, kPre, kPixel})
    for (const DensityMode density : {kPaperDensity, kOpacityDensity})
      EXPECT_EQ(batchSamplerFor(SimdIsa::kScalar, classification, density), nullptr);
}

TEST(CpuSimdDispatch, PicksTheWidestIsaTheCpuHas) {
  EXPECT_EQ(chooseSimdIsa(true, true), SimdIsa::kAvx512);
  EXPECT_EQ(chooseSimdIsa(true, false), SimdIsa::kAvx512);
  EXPECT_EQ(chooseSimdIsa(false, true), SimdIsa::kAvx2);
  EXPECT_EQ(chooseSimdIsa(false, false), SimdIsa::kScalar);
}

TEST(CpuSimdDispatch, UsesThisCpusFeatures) {
  const SimdIsa chosen = widestSimdIsa();
  EXPECT_EQ(chosen,
            chooseSimdIsa(cpuRunsSimdIsa(SimdIsa::kAvx512), cpuRunsSimdIsa(SimdIsa::kAvx2)));
  EXPECT_TRUE(cpuRunsSimdIsa(chosen));
  if (cpuRunsSimdIsa(SimdIsa::kAvx512)) {
    EXPECT_EQ(chosen, SimdIsa::kAvx512);
    EXPECT_NE(batchSamplerFor(chosen, kPost, kPaperDensity), nullptr);
    EXPECT_NE(batchSamplerFor(chosen, kPre, kPaperDensity), nullptr);
  }
}

TEST(CpuSimdDispatch, ABackendForAnIsaTheCpuLacksIsAnError) {
  for (const SimdIsa isa : {SimdIsa::kScalar, SimdIsa::kAvx2, SimdIsa::kAvx512}) {
    if (cpuRunsSimdIsa(isa)) {
      EXPECT_NE(makeCpuBackend(0, isa), nullptr);
    } else {
      EXPECT_THROW(makeCpuBackend(0, isa), InvalidArgumentError) << simdIsaName(isa);
    }
  }
}

}  // namespace

void PrintTo(SimdIsa isa, std::ostream* out) {
  *out << simdIsaName(isa);
}

}  // namespace pbvr::detail
