#include "beckon/descriptor.h"

#include "beckon/options.h"

#include <cmath>

namespace beckon {
namespace {

constexpr std::size_t kMargin = 2;  // frames touched by the kernel's padding at each end

bool FiniteRange(float lo, float hi) { return std::isfinite(lo) && std::isfinite(hi) && hi > lo; }

// True if candidate (a, ta) ranks above (b, tb): larger A first, then the earlier frame.
bool RanksAbove(float a, std::size_t ta, float b, std::size_t tb) { return a > b || (a == b && ta < tb); }

}  // namespace

#if BECKON_WITH_PERONA_MALIK
float MedianAbsGradient(const float* values, std::size_t count, std::size_t stride, float* buf) {
  if (count < 2) return 0.0F;
  const std::size_t n = count - 1;
  for (std::size_t t = 0; t < n; ++t) {
    const float g = std::fabs(values[(t + 1) * stride] - values[t * stride]);
    // Insertion sort: n <= kWindowFrames - 1, so at most ~11k comparisons, option path only.
    std::size_t j = t;
    while (j > 0 && buf[j - 1] > g) {
      buf[j] = buf[j - 1];
      --j;
    }
    buf[j] = g;
  }
  return buf[n / 2];
}
#endif  // BECKON_WITH_PERONA_MALIK

Status DescriptorConfig::Validate() const {
  using namespace options;  // the values and the bounds the CLI shares (beckon/options.h)
  constexpr auto kMaxSteps = static_cast<std::uint8_t>(kEvolutionStepsBounds.hi);
  if (static_cast<unsigned>(evolution) > static_cast<unsigned>(kLastOf<kEvolution>)) return Status::kInvalidConfig;
  if (!BECKON_WITH_PERONA_MALIK && evolution == Evolution::kPeronaMalik) return Status::kUnsupportedFeature;
  if (evolution_steps > kMaxSteps) return Status::kInvalidConfig;
  if (static_cast<unsigned>(frame) > static_cast<unsigned>(kLastOf<kDescriptorFrame>)) return Status::kInvalidConfig;
  if (static_cast<unsigned>(kind) > static_cast<unsigned>(kLastOf<kDescriptor>)) return Status::kInvalidConfig;
  if (!(pm_lambda > 0.0F && pm_lambda <= 0.25F)) return Status::kInvalidConfig;
  if (kind == DescriptorKind::kStatistics) {
#if BECKON_WITH_STATISTICS
    for (std::size_t k = 0; k < kDescriptorDim; ++k) {
      if (!std::isfinite(features.offset[k]) || !std::isfinite(features.scale[k]) || !(features.scale[k] > 0.0F)) {
        return Status::kInvalidConfig;
      }
    }
#else
    return Status::kUnsupportedFeature;  // not compiled in (BECKON_WITH_STATISTICS)
#endif
  }
  for (std::size_t a = 0; a < 3; ++a) {
    if (!FiniteRange(ranges.coord_min[a], ranges.coord_max[a])) return Status::kInvalidConfig;
  }
  if (!FiniteRange(ranges.frame_min, ranges.frame_max)) return Status::kInvalidConfig;
  return Status::kOk;
}

void GaussianSmoothInPlace(float* values, std::size_t count, std::size_t stride) {
  // out[t] = (x[t-2] + 4 x[t-1] + 6 x[t] + 4 x[t+1] + x[t+2]) / 16, indices clamped to the
  // ends. The five originals slide through registers (the output overwrites x[t] only after
  // it was read), unrolled five times so that sliding needs no moves: this is the hot loop
  // of the descriptor (8 passes x 3 axes x 150 samples), 2.5x fewer instructions on a
  // Cortex-M4 than indexing with clamps. Same arithmetic in the same order either way.
  if (count == 0) return;
  const std::size_t last = count - 1;
  if (count < 3) {
    float prev2 = values[0];
    float prev1 = values[0];
    for (std::size_t t = 0; t < count; ++t) {
      const float cur = values[t * stride];
      const float next1 = values[(t + 1 <= last ? t + 1 : last) * stride];
      const float next2 = values[(t + 2 <= last ? t + 2 : last) * stride];
      values[t * stride] = (prev2 + 4.0F * prev1 + 6.0F * cur + 4.0F * next1 + next2) * 0.0625F;
      prev2 = prev1;
      prev1 = cur;
    }
    return;
  }
  float a = values[0];       // x[t-2] (clamped)
  float b = values[0];       // x[t-1] (clamped)
  float c = values[0];       // x[t]
  float d = values[stride];  // x[t+1]
  float e = 0.0F;            // x[t+2], read in each step
  float* out = values;
  const float* in = values + 2 * stride;
  // One output; the register names rotate instead of the values (a macro, because at -Os
  // the compilers keep a lambda's captured pointers in memory).
#define BECKON_SMOOTH_STEP(p2, p1, c0, n1, n2)                        \
  n2 = *in;                                                           \
  in += stride;                                                       \
  *out = (p2 + 4.0F * p1 + 6.0F * c0 + 4.0F * n1 + n2) * 0.0625F;     \
  out += stride
  std::size_t interior = count - 2;  // outputs whose x[t+2] exists
  for (; interior >= 5; interior -= 5) {
    BECKON_SMOOTH_STEP(a, b, c, d, e);
    BECKON_SMOOTH_STEP(b, c, d, e, a);
    BECKON_SMOOTH_STEP(c, d, e, a, b);
    BECKON_SMOOTH_STEP(d, e, a, b, c);
    BECKON_SMOOTH_STEP(e, a, b, c, d);
  }
  for (; interior > 0; --interior) {
    BECKON_SMOOTH_STEP(a, b, c, d, e);
    a = b;
    b = c;
    c = d;
    d = e;
  }
#undef BECKON_SMOOTH_STEP
  *out = (a + 4.0F * b + 6.0F * c + 4.0F * d + d) * 0.0625F;  // t = last - 1: x[t+2] clamps
  out += stride;
  *out = (b + 4.0F * c + 6.0F * d + 4.0F * d + d) * 0.0625F;  // t = last: x[t+1], x[t+2] clamp
}

#if BECKON_WITH_PERONA_MALIK
void PeronaMalikInPlace(float* values, std::size_t count, std::size_t stride, float lambda, float k) {
  if (count < 2 || !(k > 0.0F)) return;
  auto at = [&](std::size_t t) -> float& { return values[t * stride]; };
  auto conductance = [k](float g) {
    const float r = g / k;
    return std::exp(-(r * r));
  };
  float prev = at(0);  // original x[t-1]; replicate end: the gradient beyond an end is 0
  for (std::size_t t = 0; t < count; ++t) {
    const float cur = at(t);
    const float north = (t == 0 ? cur : prev) - cur;
    const float south = (t + 1 < count ? at(t + 1) : cur) - cur;
    at(t) = cur + lambda * (conductance(north) * north + conductance(south) * south);
    prev = cur;
  }
}
#endif  // BECKON_WITH_PERONA_MALIK

namespace {

// SelectInstants over A(t) given by accel(t), a pure function of t: the extractor computes A
// from the smoothed positions as it goes instead of keeping 150 floats of it (600 B of RAM).
// Each A(t) the main pass compares is computed once (the sliding before / here / after and
// the values of the chosen frames are kept), so the result and the comparisons are those of
// the array version, in the same order. Out of line: its frame stays off the decision's
// deepest stack path (DecideOn's), which the caller's frame is part of.
template <class Accel>
__attribute__((noinline)) InstantFrames SelectBy(const Accel& accel, std::size_t count) {
  std::size_t chosen[kInstants] = {};
  float value[kInstants] = {};  // value[i] = accel(chosen[i])
  std::size_t n = 0;
  const std::size_t first = kMargin;
  const std::size_t last = count > 2 * kMargin ? count - 1 - kMargin : 0;  // inclusive

  // Step 5: the five largest strict local maxima, kept sorted by rank.
  if (count > 2 * kMargin) {
    float before = accel(first - 1);
    float here = accel(first);
    for (std::size_t t = first; t <= last; ++t) {
      const float after = accel(t + 1);
      const float a = here;
      if (a > before && a >= after && (n < kInstants || RanksAbove(a, t, value[n - 1], chosen[n - 1]))) {
        std::size_t j = (n < kInstants) ? n++ : n - 1;
        while (j > 0 && RanksAbove(a, t, value[j - 1], chosen[j - 1])) {
          chosen[j] = chosen[j - 1];
          value[j] = value[j - 1];
          --j;
        }
        chosen[j] = t;
        value[j] = a;
      }
      before = here;
      here = after;
    }
  }

  // Step 6: fill with the largest frames that are neither chosen nor adjacent to a chosen one.
  while (n < kInstants) {
    bool found = false;
    std::size_t best = 0;
    float best_value = 0.0F;
    for (std::size_t t = first; t <= last && count > 2 * kMargin; ++t) {
      bool blocked = false;
      for (std::size_t c = 0; c < n; ++c) {
        const std::size_t d = t > chosen[c] ? t - chosen[c] : chosen[c] - t;
        blocked = blocked || d <= 1;
      }
      if (blocked) continue;
      const float a = accel(t);
      if (!found || RanksAbove(a, t, best_value, best)) {
        best = t;
        best_value = a;
        found = true;
      }
    }
    if (!found) break;
    chosen[n] = best;
    value[n] = best_value;
    ++n;
  }
  // Still short (tiny windows only): repeat the last chosen DI, or frame 0 if none.
  for (; n < kInstants; ++n) chosen[n] = n > 0 ? chosen[n - 1] : 0;

  // Step 7: chronological order.
  for (std::size_t i = 1; i < kInstants; ++i) {
    const std::size_t v = chosen[i];
    std::size_t j = i;
    while (j > 0 && chosen[j - 1] > v) {
      chosen[j] = chosen[j - 1];
      --j;
    }
    chosen[j] = v;
  }
  InstantFrames out{};
  for (std::size_t i = 0; i < kInstants; ++i) out.frame[i] = static_cast<std::uint16_t>(chosen[i]);
  return out;
}

}  // namespace

InstantFrames SelectInstants(const float* accel, std::size_t count) {
  return SelectBy([accel](std::size_t t) { return accel[t]; }, count);
}

Status ExtractInstants(const Window& window, const DescriptorConfig& config, DescriptorScratch& scratch,
                       Descriptor* raw, InstantFrames* frames) {
  if (!window.full()) return Status::kWindowNotFull;
  constexpr std::size_t n = kWindowFrames;
  for (std::size_t t = 0; t < n; ++t) {
    const Vec3 p = window.at(t);
    for (std::size_t a = 0; a < 3; ++a) scratch.position[t][a] = p[static_cast<Eigen::Index>(a)];
  }
  for (std::size_t a = 0; a < 3; ++a) {
    float* axis = &scratch.position[0][a];
    GaussianSmoothInPlace(axis, n, 3);
    if (config.evolution == Evolution::kLinear) {
      for (std::size_t k = 0; k < config.evolution_steps; ++k) GaussianSmoothInPlace(axis, n, 3);
    } else {
#if BECKON_WITH_PERONA_MALIK
      // INTERPRETED: K is the median |gradient| of this axis after the first pass.
      const float k_edge = MedianAbsGradient(axis, n, 3, scratch.gradient);
      for (std::size_t k = 0; k < config.evolution_steps; ++k) PeronaMalikInPlace(axis, n, 3, config.pm_lambda, k_edge);
#endif  // (without it, Validate refuses kPeronaMalik)
    }
  }
  // Steps 3-4, A[t] = |a[t]| (0 at both ends), computed where step 5 compares it.
  const auto accel = [&scratch](std::size_t t) {
    if (t == 0 || t + 1 >= n) return 0.0F;
    float sum = 0.0F;
    for (std::size_t a = 0; a < 3; ++a) {
      const float acc = scratch.position[t + 1][a] - 2.0F * scratch.position[t][a] + scratch.position[t - 1][a];
      sum += acc * acc;
    }
    return std::sqrt(sum);
  };
  const InstantFrames chosen = SelectBy(accel, n);
  for (std::size_t i = 0; i < kInstants; ++i) {
    const std::size_t f = chosen.frame[i];
    for (std::size_t a = 0; a < 3; ++a) (*raw)[static_cast<Eigen::Index>(4 * i + a)] = scratch.position[f][a];
    (*raw)[static_cast<Eigen::Index>(4 * i + 3)] = static_cast<float>(f);
  }
  if (frames != nullptr) *frames = chosen;
  return Status::kOk;
}

Descriptor NoisyCopy(const Descriptor& exemplar, float margin, Rng& rng) {
  Descriptor d = exemplar;
  for (Eigen::Index k = 0; k < d.size(); ++k) d[k] *= 1.0F + rng.Uniform(-margin, margin);
  return d;
}

Descriptor ScaleDescriptor(const Descriptor& raw, const DescriptorConfig& config) {
  Descriptor out;
#if BECKON_WITH_STATISTICS
  if (config.kind == DescriptorKind::kStatistics) {
    const FeatureScaling& f = config.features;
    for (std::size_t k = 0; k < kDescriptorDim; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      out[i] = (raw[i] - f.offset[k]) / f.scale[k];
    }
    return out;
  }
#endif
  const ScalingRanges& r = config.ranges;
  for (std::size_t i = 0; i < kInstants; ++i) {
    for (std::size_t a = 0; a < 3; ++a) {
      const auto k = static_cast<Eigen::Index>(4 * i + a);
      out[k] = (raw[k] - r.coord_min[a]) / (r.coord_max[a] - r.coord_min[a]);
    }
    const auto k = static_cast<Eigen::Index>(4 * i + 3);
    out[k] = (raw[k] - r.frame_min) / (r.frame_max - r.frame_min);
  }
  return out;
}

void ScalingAccumulator::Add(const Descriptor& raw) {
  for (std::size_t i = 0; i < kInstants; ++i) {
    for (std::size_t c = 0; c < 4; ++c) {
      const float v = raw[static_cast<Eigen::Index>(4 * i + c)];
      if (count_ == 0 && i == 0) {
        min_[c] = v;
        max_[c] = v;
      }
      min_[c] = v < min_[c] ? v : min_[c];
      max_[c] = v > max_[c] ? v : max_[c];
    }
  }
  ++count_;
}

Status ScalingAccumulator::Ranges(Scaling mode, ScalingRanges* out) const {
  if (count_ == 0) return Status::kInvalidConfig;
  ScalingRanges r;
  if (mode == Scaling::kPooled) {
    float lo = min_[0];
    float hi = max_[0];
    for (std::size_t a = 1; a < 3; ++a) {
      lo = min_[a] < lo ? min_[a] : lo;
      hi = max_[a] > hi ? max_[a] : hi;
    }
    for (std::size_t a = 0; a < 3; ++a) {
      r.coord_min[a] = lo;
      r.coord_max[a] = hi;
    }
  } else {
    for (std::size_t a = 0; a < 3; ++a) {
      r.coord_min[a] = min_[a];
      r.coord_max[a] = max_[a];
    }
  }
  r.frame_min = min_[3];
  r.frame_max = max_[3];
  for (std::size_t a = 0; a < 3; ++a) {
    if (!FiniteRange(r.coord_min[a], r.coord_max[a])) return Status::kInvalidConfig;
  }
  if (!FiniteRange(r.frame_min, r.frame_max)) return Status::kInvalidConfig;
  *out = r;
  return Status::kOk;
}

}  // namespace beckon
