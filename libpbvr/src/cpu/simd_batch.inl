// pbvr: what both SIMD samplers do around core/particle_math.inl's
// sampleLanes, over their lane types: the opacity-correct test in parts of
// double lanes, the 64-bit keys, and the samplers of each mode.
//
// No include guard and no #include: included, like particle_math.inl, inside
// each sampler's namespace and target region (cpu/simd_sampling_avx2.cpp,
// cpu/simd_sampling_avx512.cpp), after its lanes and particle_math.inl. A lane
// type F names its width (F::kLanes), the double lanes of one part of it
// (F::Double, F::kParts parts) and its mask from bits (F::maskFromBits); the
// ISA defines toDouble(F, part), store(float*, F), store(double*, D),
// laneBits, and storeWide / storeRowMajor for the 64-bit results; the cells
// type gives bound(part).

/// The opacity-correct test of sampleLanes on SIMD lanes: the squeeze one
/// part of double lanes at a time; the lanes it leaves undecided take the
/// logarithm one by one, as the scalar keepCandidate does.
template <typename F, typename Cells>
typename F::Mask keepByParts(const Cells& cells, const ProjectionView& v, F alpha, F depth,
                             F distance, F u, typename F::Mask candidates) {
  using D = typename F::Double;
  constexpr int kPartLanes = F::kLanes / F::kParts;
  constexpr unsigned kPartMask = (1u << kPartLanes) - 1u;
  const F clamped = clampOpacity(alpha);
  unsigned keep = 0;
  for (int part = 0; part < F::kParts; ++part) {
    const unsigned laneMask = (laneBits(candidates) >> (kPartLanes * part)) & kPartMask;
    if (laneMask == 0) continue;
    const KeepSqueeze<D> s =
        squeezeCandidates(v.orthographic != 0, cells.bound(part), toDouble(clamped, part),
                          toDouble(depth, part), toDouble(distance, part), toDouble(u, part));
    const unsigned accept = laneMask & laneBits(s.accept);
    unsigned undecided = laneMask & ~(accept | laneBits(s.reject));
    unsigned partKeep = accept;
    if (undecided != 0) {
      alignas(64) double thresholds[kPartLanes], weights[kPartLanes];
      alignas(64) float alphas[F::kLanes];
      store(thresholds, s.threshold);
      store(weights, s.weight);
      store(alphas, alpha);
      for (; undecided != 0; undecided &= undecided - 1) {
        const int k = __builtin_ctz(undecided);
        if (thresholds[k] < unitExtinction(alphas[kPartLanes * part + k]) * weights[k])
          partKeep |= 1u << k;
      }
    }
    keep |= partKeep << (kPartLanes * part);
  }
  return F::maskFromBits(keep);
}

/// The keys makeKey(depth, payload) and subpixels row * widthSub + column of
/// the lanes, into out.key and out.subpixel from lane `first` on.
template <typename F>
void storeKeys(const SampledLanes<F>& s, const ProjectionView& v, int first, LaneResults& out) {
  storeWide(out.key + first, s.payload, bitsOf(s.depth));
  storeRowMajor(out.subpixel + first, s.row, v.widthSub, s.column);
}

/// The modes fixed at compile time (FixedModes), so that sampleLanes'
/// branches on them fold away: the ISA's sampleWithModes. Classification:
/// kPost (also pixel-classification's sampler) or kPre.
template <ClassificationMode Classification, DensityMode Density>
void sampleBatch(const CellSlots& cells, const CandidateLanes& lanes, const ParticleFrame& frame,
                 LaneResults& out) {
  sampleWithModes<Classification, Density>(cells, lanes, frame, out);
}

/// This ISA's sampler of a mode; pixel-classification samples as post does.
inline BatchSampler batchSampler(ClassificationMode classification, DensityMode density) {
  // [pre-classification][opacity density]
  static constexpr BatchSampler kSamplers[2][2] = {
      {&sampleBatch<kPost, kPaperDensity>, &sampleBatch<kPost, kOpacityDensity>},
      {&sampleBatch<kPre, kPaperDensity>, &sampleBatch<kPre, kOpacityDensity>}};
  return kSamplers[classification == kPre][density == kOpacityDensity];
}
