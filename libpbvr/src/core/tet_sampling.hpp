// pbvr: uniform points in a tetrahedron (seed, Section 3.1), for the scalar
// lane: Glassner's fold itself is core/particle_math.inl's glassnerFold, the
// one definition every backend and ISA runs.
#pragma once

#include "core/particle_math.hpp"

namespace pbvr::detail {

/// Barycentric weights of one point; w0 + w1 + w2 + w3 == 1 up to rounding.
using Barycentric = BarycentricLanes<float>;

}  // namespace pbvr::detail
