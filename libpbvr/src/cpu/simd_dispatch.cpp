// pbvr: the choice of batched sampler (see simd_sampling.hpp): which ISA this
// CPU runs, and that ISA's sampler for a mode. Kept apart from the samplers,
// which each hold the code of one ISA.
#include "cpu/simd_sampling.hpp"
#include "cpu/simd_x86.hpp"

namespace pbvr::detail {

SimdIsa chooseSimdIsa(bool hasAvx512f, bool hasAvx2) {
  if (hasAvx512f) return SimdIsa::kAvx512;
  if (hasAvx2) return SimdIsa::kAvx2;
  return SimdIsa::kScalar;
}

bool cpuRunsSimdIsa(SimdIsa isa) {
#if defined(PBVR_SIMD_X86)
  switch (isa) {
    case SimdIsa::kAvx512:
      return __builtin_cpu_supports("avx512f");
    case SimdIsa::kAvx2:
      return __builtin_cpu_supports("avx2");
    case SimdIsa::kScalar:
      break;
  }
#endif
  return isa == SimdIsa::kScalar;
}

BatchSampler batchSamplerFor(SimdIsa isa, ClassificationMode classification, DensityMode density) {
  switch (isa) {
    case SimdIsa::kAvx512:
      return avx512BatchSampler(classification, density);
    case SimdIsa::kAvx2:
      return avx2BatchSampler(classification, density);
    case SimdIsa::kScalar:
      break;
  }
  return nullptr;
}

SimdIsa widestSimdIsa() {
  static const SimdIsa widest =
      chooseSimdIsa(cpuRunsSimdIsa(SimdIsa::kAvx512), cpuRunsSimdIsa(SimdIsa::kAvx2));
  return widest;
}

const char* simdIsaName(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::kAvx512:
      return "avx512";
    case SimdIsa::kAvx2:
      return "avx2";
    case SimdIsa::kScalar:
      break;
  }
  return "scalar";
}

}  // namespace pbvr::detail
