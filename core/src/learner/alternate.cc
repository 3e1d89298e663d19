// The alternating heading search (beyond the paper; HeadingSearch::kAlternate): after a -1 the
// k-th rejection in a row turns the heading by (-1)^(k+1) k delta_max, so net +d, -d, +2d, -2d,
// ... from the last heading that was not rejected, around the circle in one sweep, instead of
// the paper's random draw. Its per-entry state: the count of rejections in a row (saturating
// at kRejectionMask).
#include "beckon/actions.h"
#include "beckon/math.h"
#include "units.h"

#if BECKON_WITH_ALTERNATE
namespace beckon {
namespace actions {
namespace units {
namespace {

// The headings one sweep tries besides the last accepted one: h + j d for j = 1, -1, 2, -2,
// ... while |j d| <= pi, pi itself once (d = 40 deg: 8, 90 deg: 3), at most kMaxSweep.
// Counted, not divided: the M0+ has no divide instruction.
constexpr unsigned kMaxSweep = 64U;
unsigned SweepLength(const LearnerConfig& config) {
  if (!(config.delta_max_rad > 0.0F)) return 1U;
  unsigned headings = 1U;
  for (float turned = config.delta_max_rad; turned < 2.0F * kPi - 1e-4F && headings <= kMaxSweep;
       turned += config.delta_max_rad) {
    ++headings;
  }
  return headings > 1U ? headings - 1U : 1U;
}

}  // namespace

unsigned SweepPosition(const ActionView& v, NodeIndex s, const LearnerConfig& config) {
  const unsigned rejections = v.rejections[s];
  const unsigned sweep = SweepLength(config);
  unsigned k = rejections > 0U ? rejections - 1U : 0U;  // rejections <= kRejectionMask
  while (k >= sweep) k -= sweep;
  return k;
}

float Correction(const ActionView& v, NodeIndex s, const LearnerConfig& config, Rng& rng) {
  if (config.search != HeadingSearch::kAlternate) return rng.Uniform(-config.delta_max_rad, config.delta_max_rad);
  const unsigned k = SweepPosition(v, s, config) + 1U;
  const float turn = static_cast<float>(k) * config.delta_max_rad;
  return (k & 1U) != 0U ? turn : -turn;
}

}  // namespace units
}  // namespace actions
}  // namespace beckon
#endif  // BECKON_WITH_ALTERNATE
