// The paper's learner: Q-Kohon on the GNG neighbourhood (algorithm.md §3-§4, Algorithm 2, eq. 3).
//
// Every entry carries an action pose (x, y, theta) relative to the start pose and its last
// reward; Q = |(x, y)|. A performed action is a base pose advanced by one step along a heading:
//   positive branch (eq. 3): base = the member of the neighbourhood with the highest Q among
//     those last rewarded +1, heading = its theta;
//   negative branch: base = s's own pose minus its rejected step, heading = theta + U(-dmax, dmax).
// The first try of a fresh entry extends its own (0, 0, theta0). The reward is recorded with
// the performed action as the entry's pose; a reward 0 trains the entry (frozen).
//
// The units beyond the paper (learner/*.cc) enter at four marked points, each of which gives
// the paper's value when the unit is compiled out or not chosen: the step length (steps), the
// correction of the negative branch (alternate), what the reward is judged against and which
// pose a rejected attempt leaves (monotone).
#include <cmath>

#include "beckon/actions.h"
#include "beckon/math.h"
#include "units.h"

namespace beckon {
namespace actions {
namespace paper {

NodeIndex BestCandidate(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count,
                        const LearnerConfig& config) {
  // Candidates: positively rewarded members; trained ones (r == 0) are thereby excluded.
  const float q_own = QValue(v.pose[s]);
  NodeIndex best = kNoNode;
  float best_q = 0.0F;
  for (std::size_t m = 0; m < count; ++m) {
    const NodeIndex n = members[m];
    if (v.reward[n] != Reward::kGood) continue;
    const float q = QValue(v.pose[n]);
    if (config.strict_q && q < q_own) continue;
    // Highest Q wins; ties prefer s, then the lowest index.
    const bool better = best == kNoNode || q > best_q || (q == best_q && best != s && (n == s || n < best));
    if (better) {
      best = n;
      best_q = q;
    }
  }
  if (best == kNoNode && v.reward[s] == Reward::kUnset) best = s;  // first try extends (0, 0, theta0)
  return best;
}

Decision Step(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count, const LearnerConfig& config,
              Rng& rng) {
  Decision d;
  d.node = s;
  d.source = s;
  const Pose& own = v.pose[s];
  const NodeIndex best = BestCandidate(v, s, members, count, config);
  const float step = units::NextStep(v, s, config);  // [steps] the paper: step_len
  float base_x = 0.0F;
  float base_y = 0.0F;
  float heading = 0.0F;
  float sine = 0.0F;
  float cosine = 0.0F;
  if (best != kNoNode) {  // positive branch, eq. (3)
    const Pose& b = v.pose[best];
    d.branch = Branch::kExtend;
    d.source = best;
    base_x = b.x;
    base_y = b.y;
    heading = b.theta;
    d.base = units::KeepsOwnPose(config) ? own : b;  // [monotone] the paper: the extended pose
  } else if (units::KeepsOwnPose(config)) {  // [monotone] from the node's own, never rejected, pose
    d.branch = Branch::kCorrect;
    base_x = own.x;
    base_y = own.y;
    heading = WrapAngle(own.theta + units::Correction(v, s, config, rng));
    d.base = own;
  } else {  // negative branch: undo the rejected step, retake it at a corrected angle
    d.branch = Branch::kCorrect;
    SinCos(own.theta, &sine, &cosine);
    const float last = units::LastStep(v, s, config);  // [steps] the paper: step_len
    base_x = own.x - last * cosine;
    base_y = own.y - last * sine;
    heading = WrapAngle(own.theta + units::Correction(v, s, config, rng));  // [alternate] the paper: U(-dmax, dmax)
    d.base = Pose{base_x, base_y, own.theta};
  }
  SinCos(heading, &sine, &cosine);
  float x = base_x + step * cosine;
  float y = base_y + step * sine;
  if (config.world_half_extent > 0.0F) {  // the robot stops at the wall: so does the action
    x = Clamp(x, -config.world_half_extent, config.world_half_extent);
    y = Clamp(y, -config.world_half_extent, config.world_half_extent);
  }
  d.action = Pose{x, y, heading};
  d.step = step;
  return d;
}

void Record(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config) {
  const NodeIndex s = d.node;
  v.reward[s] = r;
  if (r == Reward::kBad && units::KeepsOwnPose(config)) {
    v.pose[s].theta = d.action.theta;  // [monotone] the rejected heading only: the pose stays
    return;
  }
  v.pose[s] = d.action;  // the paper: the performed action, whatever its reward
}

}  // namespace paper
}  // namespace actions
}  // namespace beckon
