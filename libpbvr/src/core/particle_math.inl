// pbvr: the per-particle math, written once for every lane type.
//
// From four random words to a candidate's position, scalar, opacity, emission
// and subpixel: templates over a lane type F (core/lanes.hpp), a float on the
// GPU and in the CPU's scalar loop, a SIMD register in the CPU's batched
// samplers. A change to the math is a change here, and every backend and ISA
// follows it; the tests hold each ISA to the scalar lane bit for bit, and the
// CUDA backend to the CPU.
//
// This file has no include guard and includes nothing: it is included inside
// a namespace. core/particle_math.hpp includes it once into pbvr::detail (the
// scalar lane); each CPU SIMD sampler includes it again into a namespace of
// its own, under `#pragma GCC target` for its ISA (cpu/simd_sampling_*.cpp),
// so that these templates are compiled for that ISA there, and a function
// compiled for one ISA can never be linked in place of another's. It uses the
// types of core/kernel_views.hpp and the lane operations of core/lanes.hpp (or
// the SIMD lane headers), declared before it, and `lane_math`, an alias of
// the namespace it is included into: calls whose arguments include those
// types name it, since argument-dependent lookup would find the scalar
// lane's templates of pbvr::detail beside the SIMD ones; and
// PBVR_LANES_INLINE, how sampleLanes is declared (the SIMD samplers force it
// inline, so that their lanes stay in registers).

// --- random numbers (the counter-based design: docs/architecture.md) ---

/// Philox4x32-10 (Random123's philox4x32round and bumpkey) of the counters
/// `c`, in place, with the key (k0, k1).
template <typename U>
PBVR_HD inline void philoxRounds(U c[4], std::uint32_t k0, std::uint32_t k1) {
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k0 += 0x9E3779B9u;
      k1 += 0xBB67AE85u;
    }
    U hi0, lo0, hi1, lo1;
    mulHiLo(c[0], 0xD2511F53u, hi0, lo0);
    mulHiLo(c[2], 0xCD9E8D57u, hi1, lo1);
    const U next0 = hi1 ^ c[1] ^ k0;
    const U next2 = hi0 ^ c[3] ^ k1;
    c[0] = next0;
    c[1] = lo1;
    c[2] = next2;
    c[3] = lo0;
  }
}

/// A float in the open interval (0, 1): odd multiples of 2^-24, exact in float.
template <typename F>
PBVR_HD inline F unitOpen(typename LaneTypes<F>::Uint word) {
  return toFloat(asSigned((word >> 8) | 1u)) * (1.0f / 16777216.0f);
}

// --- uniform points in a tetrahedron (seed, Section 3.1) ---

/// Barycentric weights; w0 + w1 + w2 + w3 == 1 up to rounding.
template <typename F>
struct BarycentricLanes {
  F w0, w1, w2, w3;
};

/// Glassner's fold: uniform barycentric weights from three uniforms in (0, 1).
/// The unit cube is six tetrahedra s, t, u >= 0, s + t + u <= 1; two folds
/// (each a volume-preserving affine map) take a uniform point of the cube onto
/// one of them, and an affine map keeps uniformity. Written as selects, not
/// branches: the folds are taken at random, so a branch would be mispredicted
/// half the time on the CPU, and lanes must not diverge.
template <typename F>
PBVR_HD inline BarycentricLanes<F> glassnerFold(F s, F t, F u) {
  const F one(1.0f);
  const auto foldPrism = s + t > one;  // fold the cube into the prism s + t <= 1
  s = select(foldPrism, one - s, s);
  t = select(foldPrism, one - t, t);
  const auto foldA = t + u > one;  // fold the prism into the tetrahedron
  const F stu = s + t + u;
  const auto foldB = maskAndNot(stu > one, foldA);
  const F s2 = select(foldB, one - t - u, s);
  const F t2 = select(foldA, one - u, t);
  const F u2 = select(foldA, one - s - t, select(foldB, stu - one, u));
  return {one - s2 - t2 - u2, s2, t2, u2};
}

/// The barycentric interpolation of four corner values (seed, Eq. 8).
template <typename F>
PBVR_HD inline F weigh(const BarycentricLanes<F>& w, F v0, F v1, F v2, F v3) {
  return w.w0 * v0 + w.w1 * v1 + w.w2 * v2 + w.w3 * v3;
}

// --- the transfer function ---

/// `v > 0 ? v : 0`, then `v < high ? v : high`: NaN becomes 0.
template <typename F>
PBVR_HD inline F clampBelow(F v, F high) {
  v = select(v > 0.0f, v, F(0.0f));
  return select(v < high, v, high);
}

template <typename F>
PBVR_HD inline F lerpLane(F a, F b, F fraction) {
  return a + fraction * (b - a);
}

/// Where a scalar falls in the TF table: between entry and entry + 1, at
/// `fraction`; clamped at both ends, NaN at the first entry.
template <typename F>
struct TfPosition {
  typename LaneTypes<F>::Int entry;
  F fraction;
};

template <typename F>
PBVR_HD inline TfPosition<F> tfPosition(const TfView& tf, F scalar) {
  const F x = clampBelow((scalar - tf.rangeMin) * tf.scale, F(static_cast<float>(tf.size - 1)));
  const auto entry = minLane(truncToInt(x), tf.size - 2);
  return {entry, x - toFloat(entry)};
}

/// The TF's opacity at `scalar` (lookupTf(tf, scalar).a).
template <typename F>
PBVR_HD inline F tfOpacity(const TfView& tf, F scalar) {
  const TfPosition<F> p = lane_math::tfPosition(tf, scalar);
  const float* alpha = &tf.table[0].a;  // Rgba is four packed floats
  return lerpLane(gatherLane(alpha, p.entry, 4), gatherLane(alpha, p.entry + 1, 4), p.fraction);
}

/// One 8-bit channel: clamped to [0, 1], then v * 255 + 0.5 (a multiply and
/// an add, each rounded) truncated.
template <typename F>
PBVR_HD inline typename LaneTypes<F>::Uint channel8(F v) {
  return asUnsigned(truncToInt(clampBelow(v, F(1.0f)) * 255.0f + 0.5f));
}

/// Pre-classification payload: 8-bit RGB (alpha has already decided emission).
template <typename F>
PBVR_HD inline typename LaneTypes<F>::Uint packRgb8Lanes(F r, F g, F b) {
  return channel8(r) | (channel8(g) << 8) | (channel8(b) << 16);
}

// --- projection into the subpixel buffer ---

template <typename F>
struct ProjectedLanes {
  typename LaneTypes<F>::Mask inView;
  F depth;                                 // view depth; in [near, far] where inView
  F dx, dy, dz;                            // the point minus the eye
  typename LaneTypes<F>::Int column, row;  // the subpixel, where inView (row 0 at the top)
};

/// Drops points behind the camera, outside [near, far] and outside the image.
template <typename F>
PBVR_HD inline ProjectedLanes<F> projectLanes(const ProjectionView& v, F x, F y, F z) {
  ProjectedLanes<F> out{};
  out.dx = x - v.eye[0];
  out.dy = y - v.eye[1];
  out.dz = z - v.eye[2];
  out.depth = out.dx * v.forward[0] + out.dy * v.forward[1] + out.dz * v.forward[2];
  out.inView = maskAnd(out.depth >= v.nearPlane, out.depth <= v.farPlane);
  if (!anyLane(out.inView)) return out;
  const F xe = out.dx * v.right[0] + out.dy * v.right[1] + out.dz * v.right[2];
  const F ye = out.dx * v.up[0] + out.dy * v.up[1] + out.dz * v.up[2];
  const F scale = v.orthographic ? F(v.focal) : v.focal / out.depth;
  const F sx = (v.centerX + xe * scale) - v.windowX;
  const F sy = (v.centerY - ye * scale) - v.windowY;
  out.inView = maskAnd(out.inView, maskAnd(maskAnd(sx >= 0.0f, sy >= 0.0f),
                                           maskAnd(sx < static_cast<float>(v.widthSub),
                                                   sy < static_cast<float>(v.heightSub))));
  if (!anyLane(out.inView)) return out;
  out.column = truncToInt(sx);
  out.row = truncToInt(sy);
  // Rounding at the far edge.
  out.inView = maskAnd(out.inView, maskAnd(out.column < v.widthSub, out.row < v.heightSub));
  return out;
}

// --- the opacity-correct emission test (core/opacity_density.hpp) ---

/// alpha clamped to [0, kMaxCorrectOpacity]; NaN becomes kMaxCorrectOpacity.
template <typename F>
PBVR_HD inline F clampOpacity(F alpha) {
  const F low = select(alpha > 0.0f, alpha, F(0.0f));
  return select(alpha < kMaxCorrectOpacity, low, F(kMaxCorrectOpacity));
}

/// The squeeze a <= -ln(1 - a) <= a / (1 - a) of the test u * bound < sigma_u * w,
/// in double lanes D: `accept` and `reject` decide most candidates without the
/// logarithm; the rest keep the candidate when threshold < unitExtinction(alpha) * weight.
template <typename D>
struct KeepSqueeze {
  decltype(D() < D()) accept, reject;  // bool for the scalar lane
  D threshold, weight;
};

template <typename D>
PBVR_HD inline KeepSqueeze<D> squeezeCandidates(bool orthographic, D bound, D clampedAlpha, D depth,
                                                D distance, D u) {
  const D weight = orthographic ? D(1.0) : distance / (depth * depth * depth);
  const D threshold = u * bound;
  const D aw = clampedAlpha * weight;
  return {threshold < aw, threshold * (1.0 - clampedAlpha) >= aw, threshold, weight};
}

// --- one candidate, from random numbers to its subpixel ---

template <typename F>
struct SampledLanes {
  typename LaneTypes<F>::Mask emitted;  // passed the opacity test
  typename LaneTypes<F>::Mask inView;   // emitted and inside the view
  F depth;                              // the key's depth, where inView
  typename LaneTypes<F>::Uint payload;  // the key's payload, where inView
  typename LaneTypes<F>::Int column, row;
};

template <typename F, typename Cells>
PBVR_HD inline F weighCorners(const BarycentricLanes<F>& w, const Cells& cells, CornerValue value) {
  return weigh(w, cells.corner(value, 0), cells.corner(value, 1), cells.corner(value, 2),
               cells.corner(value, 3));
}

/// Candidate `index` (its low and high words, per lane) of each lane's cell:
/// position by Glassner's fold, scalar by barycentric interpolation, emission
/// by thinning to the opacity (paper mode) or to the opacity-correct density
/// (which needs the depth, so it projects first), then projection. Lanes
/// outside `valid` emit nothing. `cells` gives each lane its cell:
/// corner(value, k), paperBound() (the cell's bound as a float), cellIdLow()
/// and cellIdHigh(); keepCandidates(cells, ...) is found beside its type.
/// `modes`: FrameModes or FixedModes (core/kernel_views.hpp).
template <typename F, typename Cells, typename Modes>
PBVR_LANES_INLINE SampledLanes<F> sampleLanes(const Cells& cells,
                                              typename LaneTypes<F>::Uint indexLow,
                                              typename LaneTypes<F>::Uint indexHigh,
                                              typename LaneTypes<F>::Mask valid,
                                              const ParticleFrame& frame, Modes modes) {
  using Uint = typename LaneTypes<F>::Uint;
  // Counter (cell, index low, index high, purpose ^ cell high), key the seed.
  Uint r[4] = {cells.cellIdLow(), indexLow, indexHigh,
               cells.cellIdHigh() ^ (static_cast<std::uint32_t>(RandomPurpose::Particle) << 24)};
  philoxRounds(r, static_cast<std::uint32_t>(frame.seed),
               static_cast<std::uint32_t>(frame.seed >> 32));
  const BarycentricLanes<F> w =
      glassnerFold(unitOpen<F>(r[0]), unitOpen<F>(r[1]), unitOpen<F>(r[2]));

  SampledLanes<F> out{};
  F alpha;
  if (modes.classification == kPre) {
    alpha = weighCorners(w, cells, kCornerAlpha);
    out.payload =
        packRgb8Lanes(weighCorners(w, cells, kCornerRed), weighCorners(w, cells, kCornerGreen),
                      weighCorners(w, cells, kCornerBlue));
  } else {
    const F scalar = weighCorners(w, cells, kCornerScalar);
    alpha = lane_math::tfOpacity(frame.tf, scalar);
    out.payload = bitsOf(scalar);  // the colour is looked up when superimposing
  }

  const F u = unitOpen<F>(r[3]);
  const F px = weighCorners(w, cells, kCornerX);
  const F py = weighCorners(w, cells, kCornerY);
  const F pz = weighCorners(w, cells, kCornerZ);
  ProjectedLanes<F> p;
  if (modes.density == kOpacityDensity) {
    p = lane_math::projectLanes(frame.projection, px, py, pz);
    out.emitted = maskAnd(p.inView, valid);
    out.inView = out.emitted;
    if (!anyLane(out.emitted)) return out;
    const F distance = sqrtLane(p.dx * p.dx + p.dy * p.dy + p.dz * p.dz);
    out.emitted = keepCandidates(cells, frame.projection, alpha, p.depth, distance, u, out.emitted);
    out.inView = out.emitted;
  } else {
    // u * a < alpha: kept with probability alpha / a (core/particle.hpp's cellBound).
    out.emitted = maskAnd(valid, u * cells.paperBound() < alpha);
    out.inView = out.emitted;
    if (!anyLane(out.emitted)) return out;
    p = lane_math::projectLanes(frame.projection, px, py, pz);
    out.inView = maskAnd(out.emitted, p.inView);
  }
  out.depth = p.depth;
  out.column = p.column;
  out.row = p.row;
  return out;
}
