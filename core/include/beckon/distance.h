#pragma once
// Squared Euclidean distance of two descriptors, the hot loop of the GNG and kNN searches.
//
// Four interleaved accumulators break the add-latency chain (about 3x faster than one on an
// out-of-order core; the same cost on a Cortex-M). The summation order is fixed by this code,
// not by the compiler (no -ffast-math, -ffp-contract=off), so host and target agree bit for
// bit. Float addition of non-negative terms is monotone, so a partial sum that exceeds
// `bound` proves the full sum does too: the search may stop early and still pick exactly the
// nodes a full computation would.

#include <cstddef>
#include <limits>

#include "beckon/types.h"

#if defined(__SSE2__) && !defined(BECKON_SCALAR_DISTANCE)
#include <xmmintrin.h>
#endif

namespace beckon {

/// The scalar path: a and b with their components `a_stride` and `b_stride` floats apart
/// (contiguous descriptors: 1; GNG weight columns, gng::Column: kNodeLanes).
inline float SquaredDistanceStrided(const float* a, std::size_t a_stride, const float* b, std::size_t b_stride,
                                    float bound = std::numeric_limits<float>::infinity()) {
  // Four named accumulators, not an array: at -Os GCC keeps an array in memory (a load and a
  // store per term on the Cortex-M).
  float s0 = 0.0F, s1 = 0.0F, s2 = 0.0F, s3 = 0.0F;
  for (std::size_t k = 0; k < kDescriptorDim; k += 4, a += 4 * a_stride, b += 4 * b_stride) {
    const float d0 = a[0] - b[0];
    const float d1 = a[a_stride] - b[b_stride];
    const float d2 = a[2 * a_stride] - b[2 * b_stride];
    const float d3 = a[3 * a_stride] - b[3 * b_stride];
    s0 += d0 * d0;
    s1 += d1 * d1;
    s2 += d2 * d2;
    s3 += d3 * d3;
    if (k >= 4 && k <= 12 && (s0 + s1) + (s2 + s3) > bound) break;  // after 8, 12, 16 terms
  }
  return (s0 + s1) + (s2 + s3);
}

inline float SquaredDistance(const Descriptor& a, const Descriptor& b,
                             float bound = std::numeric_limits<float>::infinity()) {
  static_assert(kDescriptorDim % 4 == 0, "the descriptor splits into groups of four");
  const float* pa = a.data();
  const float* pb = b.data();
  // Lane l accumulates terms l, l + 4, l + 8, ... On x86 the four lanes are one SSE register;
  // each lane performs the same IEEE operations in the same order as the scalar code, so both
  // paths (and the Cortex-M build) give identical bits.
#if defined(__SSE2__) && !defined(BECKON_SCALAR_DISTANCE)
  __m128 acc = _mm_setzero_ps();
  // (s0 + s1) + (s2 + s3) in lane 0, exactly as the scalar path adds (IEEE addition commutes).
  auto horizontal = [](__m128 v) {
    const __m128 pairs = _mm_add_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_cvtss_f32(_mm_add_ss(pairs, _mm_movehl_ps(pairs, pairs)));
  };
  for (std::size_t k = 0; k < kDescriptorDim; k += 4) {
    const __m128 d = _mm_sub_ps(_mm_loadu_ps(pa + k), _mm_loadu_ps(pb + k));
    acc = _mm_add_ps(acc, _mm_mul_ps(d, d));
    if (k >= 4 && k <= 12 && horizontal(acc) > bound) break;  // after 8, 12, 16 terms
  }
  return horizontal(acc);
#else
  return SquaredDistanceStrided(pa, 1, pb, 1, bound);
#endif
}

}  // namespace beckon
