#pragma once
// Spec §3 and §6: the goal-based automatic teacher and the Table I goals.

#include <cstddef>
#include <cstdint>

#include "beckon/actions.h"
#include "beckon/types.h"

namespace beckon {

enum class Gesture : std::uint8_t { kComeCloser = 0, kGoAway = 1, kStop = 2 };
inline constexpr std::size_t kGestureCount = 3;

/// The one spelling of each gesture: "come_closer", "go_away", "stop" (file names, JSON,
/// the CLI, the firmware's trace).
const char* GestureKey(Gesture g);
/// For people: "come closer", "go away", "stop".
const char* GestureTitle(Gesture g);

/// A goal configuration relative to the start pose (turtlesim units, radians).
struct Goal {
  float x;
  float y;
  float theta;
};

/// Table I of the paper.
inline constexpr Goal kTableIGoals[kGestureCount] = {
    {3.95F, 3.95F, 0.78539816F},    // come closer, 45 deg
    {3.95F, -3.95F, -0.78539816F},  // go away, 315 deg
    {-3.95F, -3.95F, -2.3561945F},  // stop, 225 deg
};

/// A learner's "done" tolerance, turtlesim units: its fresh step length. Spec §3's teacher says
/// done within one step of the goal (the paper's learner: 0.1); the few-rewards preset's first
/// step is 1 unit, about the turtle's own length on the teaching page (45 px per unit), so
/// "done" there is "the turtle covers the goal", what a person can judge by eye, and the region
/// search settles boxes (region_settle 0.2) well inside it. One value per learner: the
/// automatic teacher, the teaching page (state world.tolerance), goal_teacher, the simulated
/// teachers and `beckon experiment` all use it unless a --tolerance says otherwise.
constexpr float DoneTolerance(const LearnerConfig& learner) { return learner.step_len; }

/// Distance in (x, y) from a pose to a goal (algorithm.md §6 per-sample error).
float GoalError(const Pose& p, const Goal& goal);

/// The automatic reward (algorithm.md §3): 0 if the action is within tolerance of the goal, +1 if it
/// is closer to the goal than its base, else -1. A trained decision (no move) that misses
/// is therefore -1.
Reward GoalReward(const Decision& d, const Goal& goal, float tolerance);

}  // namespace beckon
