// The walk (beyond the paper; on with any spread): a cluster learns as one walk instead of one
// walk per node. An untrained node continues the walk of its cluster's most recently improved
// node (Decision::follows): the decision is that node's next step, a -1 is that node's
// rejection (its search goes on), a +1 moves the deciding node there. Its per-entry state: the
// stamp of the entry's last improvement (0: never), from the table's clock.
#include "beckon/actions.h"
#include "units.h"

#if BECKON_WITH_WALK
namespace beckon {
namespace actions {
namespace walk {

bool Follows(const ActionView& v, NodeIndex s, NodeIndex follow, const LearnerConfig& config) {
  return config.spread != Spread::kNone && follow != kNoNode && follow != s && v.reward[follow] != Reward::kDone &&
         v.reward[follow] != Reward::kUnset && v.stamp[follow] != 0U && v.stamp[follow] > v.stamp[s];
}

// A stamp marks the walk a cluster follows: an improvement, and under kNearest and kShared any answer (a
// "bad" cuts the region too; the next performance of the gesture goes on from it).
void Stamp(const ActionView& v, NodeIndex node, Reward r, const LearnerConfig& config) {
#if BECKON_WITH_NEAREST
  const bool stamps = r != Reward::kBad || FollowsNearest(config.spread);
#else
  (void)config;
  const bool stamps = r != Reward::kBad;
#endif
  if (stamps) v.stamp[node] = ++*v.clock;
}

}  // namespace walk
}  // namespace actions
}  // namespace beckon
#endif  // BECKON_WITH_WALK
