#pragma once
// Value types shared by every core module.

#include <Eigen/Core>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/status.h"

namespace beckon {

/// One joint position in metres, sensor space.
using Vec3 = Eigen::Matrix<float, 3, 1>;

/// The 20-float descriptor: five dynamic instants (x, y, z, frame), chronological.
using Descriptor = Eigen::Matrix<float, static_cast<int>(kDescriptorDim), 1>;

/// A robot configuration relative to the start pose (0, 0, 0): turtlesim units and radians,
/// theta in (-pi, pi].
struct Pose {
  float x = 0.0F;
  float y = 0.0F;
  float theta = 0.0F;
};

/// The last reward a learner entry received. kUnset until the first reward.
enum class Reward : std::int8_t { kBad = -1, kDone = 0, kGood = 1, kUnset = 2 };

/// A reward given as a number (-1 bad, 0 done, +1 good: the teaching page's JSON, a file, a
/// fuzzer's byte). The one place an integer becomes a Reward; anything else is
/// kRewardOutOfRange and leaves *out as it was.
inline constexpr Status RewardFromInt(int value, Reward* out) {
  if (value < -1 || value > 1) return Status::kRewardOutOfRange;
  *out = static_cast<Reward>(value);
  return Status::kOk;
}

/// Whether r is a reward a teacher can give (kUnset and values cast from outside the enum are not).
inline constexpr bool IsGivenReward(Reward r) { return r == Reward::kBad || r == Reward::kDone || r == Reward::kGood; }

/// Index of a GNG node or kNN memory entry.
using NodeIndex = std::uint16_t;
inline constexpr NodeIndex kNoNode = 0xFFFF;

}  // namespace beckon
