#include "beckon/teacher.h"

#include "beckon/math.h"

namespace beckon {

const char* GestureKey(Gesture g) {
  switch (g) {
    case Gesture::kComeCloser: return "come_closer";
    case Gesture::kGoAway: return "go_away";
    case Gesture::kStop: return "stop";
  }
  return "?";
}

const char* GestureTitle(Gesture g) {
  switch (g) {
    case Gesture::kComeCloser: return "come closer";
    case Gesture::kGoAway: return "go away";
    case Gesture::kStop: return "stop";
  }
  return "?";
}

float GoalError(const Pose& p, const Goal& goal) { return Hypot(p.x - goal.x, p.y - goal.y); }

Reward GoalReward(const Decision& d, const Goal& goal, float tolerance) {
  const float e_new = GoalError(d.action, goal);
  if (e_new <= tolerance) return Reward::kDone;
  return e_new < GoalError(d.base, goal) ? Reward::kGood : Reward::kBad;
}

}  // namespace beckon
