// pbvr: what the SIMD sampler files need of x86-64: PBVR_SIMD_X86 where the
// build targets it with GCC or Clang (elsewhere the samplers compile to
// nothing and the scalar lane runs), and the intrinsics.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#define PBVR_SIMD_X86 1
#include <immintrin.h>
// GCC 12 warns inside its own intrinsics, whose _mm256/_mm512_undefined_* are
// deliberately uninitialised (GCC bug 105593, fixed in GCC 13).
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#endif
