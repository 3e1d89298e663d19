// Spread (beyond the paper; LearnerConfig::spread): a node tries a trained node's action, as it
// is, before it walks (Branch::kAdopt). Two units:
//   adopt   (kNeighbours, kComponent) the nearest trained node of its GNG cluster (the model
//           finds it: ClusterHint::adopt); once refused, never again. Per-entry state: that
//           refusal (ActionTable's adoption_refused).
//   taught  (kTaught, kNearest) every taught action, nearest taught node to the input first,
//           each cell of the world once (TaughtCell). Per-entry state: the cells tried.
#include "beckon/actions.h"
#include "units.h"

namespace beckon {
namespace actions {

#if BECKON_WITH_TAUGHT
unsigned TaughtCell(const Pose& action, const LearnerConfig& config) {
  const float half = config.world_half_extent > 0.0F ? config.world_half_extent : 8.0F;
  const float scale = 2.0F / half;  // cells of half / 2 units: index = (x + half) / (half / 2)
  float fx = Clamp((action.x + half) * scale, 0.0F, 3.0F);
  float fy = Clamp((action.y + half) * scale, 0.0F, 3.0F);
  if (!(fx >= 0.0F)) fx = 0.0F;  // poses are finite; a NaN must still not reach the conversion
  if (!(fy >= 0.0F)) fy = 0.0F;
  return static_cast<unsigned>(fx) + 4U * static_cast<unsigned>(fy);
}
#endif

#if BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT
bool WantsAdoption(const ActionView& v, NodeIndex s, const LearnerConfig& config) {
#if BECKON_WITH_TAUGHT
  if (AdoptsTaught(config.spread)) return v.reward[s] != Reward::kDone;  // the hint skips what s tried
#endif
#if BECKON_WITH_ADOPT
  return config.spread != Spread::kNone && !v.adoption_refused[s] &&
         (v.reward[s] == Reward::kUnset || v.reward[s] == Reward::kGood);
#else
  return false;
#endif
}

namespace spread {

void Answer(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config) {
  const NodeIndex s = d.node;
#if BECKON_WITH_TAUGHT
  if (AdoptsTaught(config.spread)) {
    // Tried, not done: never offered again; a +1 walks on from the taught action.
    if (r != Reward::kDone) v.tried[s] = static_cast<std::uint16_t>(v.tried[s] | (1U << TaughtCell(d.action, config)));
    if (r != Reward::kBad) {
      v.pose[s] = d.action;
      v.reward[s] = r;
      units::ClearRejections(v, s);
    }
    return;
  }
#endif
#if BECKON_WITH_ADOPT
  if (r == Reward::kBad) {  // not this node's action: keep the pose, never offer it again
    v.adoption_refused[s] = 1U;
    return;
  }
  v.pose[s] = d.action;  // its step length stays: it walks on from the adopted pose
  v.reward[s] = r;
  units::ClearRejections(v, s);
#else
  (void)d;
  (void)r;
  (void)config;
#endif
}

}  // namespace spread
#endif  // BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT

}  // namespace actions
}  // namespace beckon
