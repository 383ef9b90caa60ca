// pbvr: the instruction sets the CPU backend has a batched sampler for, and
// which one a CPU runs (cpu/simd_dispatch.cpp).
#pragma once

namespace pbvr::detail {

/// The instruction sets with a batched sampler, narrowest first. kScalar is
/// the scalar lane, sampleParticle, one candidate at a time.
enum class SimdIsa { kScalar, kAvx2, kAvx512 };

/// The sampler a CPU with these features gets: the widest it can run. A pure
/// function of its inputs, so that the choice is tested on any CPU.
SimdIsa chooseSimdIsa(bool hasAvx512f, bool hasAvx2);

/// Whether this CPU runs `isa`'s instructions: kScalar always, the others only
/// in a build for x86-64 (the OS must save their registers, which
/// __builtin_cpu_supports checks).
bool cpuRunsSimdIsa(SimdIsa isa);

/// chooseSimdIsa of this CPU's features: what the CPU backend uses unless told.
SimdIsa widestSimdIsa();

/// "scalar", "avx2", "avx512".
const char* simdIsaName(SimdIsa isa);

}  // namespace pbvr::detail
