// pbvr: the per-particle math (core/particle_math.inl) for the scalar lane:
// what the CUDA kernels and the CPU's scalar loop run.
#pragma once

#include <cstdint>

#include "core/hd.hpp"
#include "core/kernel_views.hpp"
#include "core/lanes.hpp"
#include "pbvr/render_settings.hpp"

#define PBVR_LANES_INLINE PBVR_HD inline
namespace pbvr::detail {
namespace lane_math = ::pbvr::detail;
#include "core/particle_math.inl"
}  // namespace pbvr::detail
#undef PBVR_LANES_INLINE
