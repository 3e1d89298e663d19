#pragma once
// The kernel body of gng_lanes.h, instantiated once per vector width by the unit that
// includes it (each unit defines BECKON_LANES_WIDTH first). Internal linkage only.

#include <cstddef>
#include <cstdint>

#include "gng_lanes.h"

#ifndef BECKON_LANES_WIDTH
#error "define BECKON_LANES_WIDTH (16, 8 or 4) before including gng_lanes_body.h"
#endif

namespace beckon::gng::lanes {
namespace {

constexpr std::size_t kW = BECKON_LANES_WIDTH;
constexpr std::size_t kDim = 20;    // kDescriptorDim (config.h), checked in gng.cc
constexpr std::size_t kBlock = 16;  // kNodeLanes (gng.h): nodes per storage block
using F = float __attribute__((vector_size(4 * kW)));
using I = std::int32_t __attribute__((vector_size(4 * kW)));

#define BECKON_LANES_INLINE inline __attribute__((always_inline))
// The lane indices, and each xor s (the shuffle indices of Swap; GCC and clang both take
// __builtin_shufflevector).
#if BECKON_LANES_WIDTH == 16
#define BECKON_LANES_IOTA {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}
#define BECKON_LANES_XOR(s)                                                                                 \
  0 ^ (s), 1 ^ (s), 2 ^ (s), 3 ^ (s), 4 ^ (s), 5 ^ (s), 6 ^ (s), 7 ^ (s), 8 ^ (s), 9 ^ (s), 10 ^ (s), 11 ^ (s), \
      12 ^ (s), 13 ^ (s), 14 ^ (s), 15 ^ (s)
#elif BECKON_LANES_WIDTH == 8
#define BECKON_LANES_IOTA {0, 1, 2, 3, 4, 5, 6, 7}
#define BECKON_LANES_XOR(s) 0 ^ (s), 1 ^ (s), 2 ^ (s), 3 ^ (s), 4 ^ (s), 5 ^ (s), 6 ^ (s), 7 ^ (s)
#else
#define BECKON_LANES_IOTA {0, 1, 2, 3}
#define BECKON_LANES_XOR(s) 0 ^ (s), 1 ^ (s), 2 ^ (s), 3 ^ (s)
#endif

template <class V>
BECKON_LANES_INLINE void Load(V* out, const void* p) {
  __builtin_memcpy(out, p, sizeof *out);
}

// Lane l is set where alive[l] != 0. The flags are 0 or 1 (the model image refuses others), so
// one multiplication gathers 8 of them into the bits of a byte; a lane then tests its bit.
// (GCC 12 widens bytes to ints lane by lane, through memory, which stalls the loop.)
BECKON_LANES_INLINE I AliveLanes(const std::uint8_t* p) {
  std::uint32_t bits = 0;
  for (std::size_t half = 0; half < (kW + 7) / 8; ++half) {
    std::uint64_t flags = 0;
    __builtin_memcpy(&flags, p + 8 * half, kW < 8 ? kW : 8);
    bits |= static_cast<std::uint32_t>((flags * 0x0102040810204080ULL) >> 56U) << (8 * half);
  }
#if BECKON_LANES_WIDTH == 16
  const I lane_bit = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384, 32768};
#elif BECKON_LANES_WIDTH == 8
  const I lane_bit = {1, 2, 4, 8, 16, 32, 64, 128};
#else
  const I lane_bit = {1, 2, 4, 8};
#endif
  return ((I{} + static_cast<std::int32_t>(bits)) & lane_bit) != 0;
}

BECKON_LANES_INLINE F Min(F a, F b) { return b < a ? b : a; }
BECKON_LANES_INLINE F Max(F a, F b) { return b < a ? a : b; }

// Lane l of the result holds lane l ^ kStep of v (a butterfly: after log2(kW) steps every
// lane has seen every other). The mask is a literal so that it folds to one permute.
template <std::int32_t kStep, class V>
BECKON_LANES_INLINE V Swap(V v) {
  return __builtin_shufflevector(v, v, BECKON_LANES_XOR(kStep));
}

// Runs f(Swap<1>), f(Swap<2>), ... up to kW / 2.
template <class G>
BECKON_LANES_INLINE void Butterfly(G&& step) {
  step([](auto v) { return Swap<1>(v); });
  step([](auto v) { return Swap<2>(v); });
#if BECKON_LANES_WIDTH >= 8
  step([](auto v) { return Swap<4>(v); });
#endif
#if BECKON_LANES_WIDTH >= 16
  step([](auto v) { return Swap<8>(v); });
#endif
}

// Smallest and second smallest of the multiset of per-lane pairs (m1 <= m2 in every lane):
// {a1 <= a2} and {b1 <= b2} merge to min(a1, b1), min(max(a1, b1), min(a2, b2)).
BECKON_LANES_INLINE void TwoSmallest(const F* m1, const F* m2, float* out1, float* out2) {
  F a1 = *m1;
  F a2 = *m2;
  Butterfly([&](auto swap) {
    const F b1 = swap(a1);
    const F b2 = swap(a2);
    a2 = Min(Max(a1, b1), Min(a2, b2));
    a1 = Min(a1, b1);
  });
  *out1 = a1[0];
  *out2 = a2[0];
}

BECKON_LANES_INLINE std::int32_t LowestLane(const I* v) {
  I a = *v;
  Butterfly([&](auto swap) {
    const I b = swap(a);
    a = b < a ? b : a;
  });
  return a[0];
}

// Slot order decides ties, as in the scalar scan: s1 is the first node at the smallest
// distance, s2 the first other node at the second smallest of the multiset of distances.
BECKON_LANES_INLINE void NearestBody(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride,
                                     float* dist, Result* out) {
  const float inf = __builtin_inff();
  const F infs = F{} + inf;
  const std::size_t blocks = stride / kW;
  F m1 = infs;
  F m2 = infs;
  for (std::size_t b = 0; b < blocks; ++b) {
    // Storage blocks are 16 nodes (kBlock); a narrower kernel takes them in kW-lane parts.
    const float* wb = w + (b * kW / kBlock) * kBlock * kDim + (b * kW) % kBlock;
    F s[4];
    for (std::size_t k = 0; k < kDim; k += 4) {
      for (std::size_t l = 0; l < 4; ++l) {
        F wk;
        Load(&wk, wb + (k + l) * kBlock);
        const F d = x[k + l] - wk;
        s[l] = k == 0 ? d * d : s[l] + d * d;  // 0 + d * d is d * d: a square is never -0
      }
    }
    F d = (s[0] + s[1]) + (s[2] + s[3]);
    d = (AliveLanes(alive + b * kW) & (d < infs)) ? d : infs;  // free slots never win
    __builtin_memcpy(dist + b * kW, &d, sizeof d);
    const F hi = d < m1 ? m1 : d;  // the two smallest per lane: m2 = min(m2, max(m1, d))
    m2 = hi < m2 ? hi : m2;
    m1 = d < m1 ? d : m1;
  }
  float d1 = inf;
  float d2 = inf;
  TwoSmallest(&m1, &m2, &d1, &d2);
  *out = Result{-1, -1, 0.0F, 0.0F};
  if (!(d1 < inf)) return;
  const I iota = BECKON_LANES_IOTA;
  const F v1 = F{} + d1;
  const F v2 = F{} + d2;
  I first1 = I{} + static_cast<std::int32_t>(stride);
  I first2 = first1;
  for (std::size_t b = 0; b < blocks; ++b) {
    F d;
    Load(&d, dist + b * kW);
    const I index = iota + static_cast<std::int32_t>(b * kW);
    first1 = ((d == v1) & (index < first1)) ? index : first1;
    first2 = ((d == v2) & (index < first2)) ? index : first2;
  }
  out->s1 = LowestLane(&first1);
  out->d1 = d1;
  if (!(d2 < inf)) return;
  std::int32_t s2 = LowestLane(&first2);
  if (s2 == out->s1) {  // d2 == d1: s2 is the next node at that distance
    s2 = -1;
    for (std::size_t i = static_cast<std::size_t>(out->s1) + 1U; i < stride && s2 < 0; ++i) {
      if (dist[i] == d2) s2 = static_cast<std::int32_t>(i);
    }
  }
  out->s2 = s2;
  out->d2 = d2;
}

// Block by block, in kW-lane parts; a part without a moving node is not touched. A touched
// part is a read-modify-write of 20 vectors (the search only reads), so the loop is lean:
// the input's component is broadcast from memory (20 broadcasts kept for all blocks went to
// the stack, one more load of a whole vector each), and the loop is unrolled.
BECKON_LANES_INLINE void MoveBody(float* w, const float* x, const std::uint32_t* row, std::size_t stride,
                                  std::size_t winner, float eps_b, float eps_n) {
  const I iota = BECKON_LANES_IOTA;
  for (std::size_t first = 0; first < stride; first += kBlock) {
    std::uint32_t nodes = (row[first / 32U] >> (first % 32U)) & 0xFFFFU;  // stride < capacity + 16
    if (winner - first < kBlock) nodes |= 1U << (winner - first);
    float* block = w + first * kDim;
    for (std::size_t part = 0; part < kBlock; part += kW) {
      const std::uint32_t bits = (nodes >> part) & ((1U << kW) - 1U);
      if (bits == 0U) continue;
      const I moving = ((I{} + static_cast<std::int32_t>(bits)) >> iota & 1) != 0;
      const I index = iota + static_cast<std::int32_t>(first + part);
      const F rate = index == static_cast<std::int32_t>(winner) ? F{} + eps_b : F{} + eps_n;
#pragma GCC unroll 20
      for (std::size_t k = 0; k < kDim; ++k) {
        float* p = block + k * kBlock + part;
        F wk;
        Load(&wk, p);
        const F moved = wk + rate * (x[k] - wk);
        wk = moving ? moved : wk;
        __builtin_memcpy(p, &wk, sizeof wk);
      }
    }
  }
}

BECKON_LANES_INLINE void ScaleBody(float* p, std::size_t n, float keep) {
  std::size_t i = 0;
  for (; i + kW <= n; i += kW) {
    F v;
    Load(&v, p + i);
    v *= keep;
    __builtin_memcpy(p + i, &v, sizeof v);
  }
  for (; i < n; ++i) p[i] *= keep;
}

#undef BECKON_LANES_INLINE
#undef BECKON_LANES_IOTA
#undef BECKON_LANES_XOR

}  // namespace
}  // namespace beckon::gng::lanes
