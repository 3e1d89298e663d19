#include "beckon/teacher.h"

#include "beckon/math.h"

namespace beckon {

float GoalError(const Pose& p, const Goal& goal) { return Hypot(p.x - goal.x, p.y - goal.y); }

Reward GoalReward(const Decision& d, const Goal& goal, float tolerance) {
  const float e_new = GoalError(d.action, goal);
  if (e_new <= tolerance) return Reward::kDone;
  return e_new < GoalError(d.base, goal) ? Reward::kGood : Reward::kBad;
}

}  // namespace beckon
