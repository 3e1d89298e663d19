#pragma once
// Spec §3-§4: the action learner (Algorithm 2, eq. 3, the "turtle-step" reading).
//
// Every entry (a GNG node or a kNN memory entry) carries an action pose (x, y, theta)
// relative to the start pose, and its last reward. Q = |(x, y)| is derived, never stored.
// A performed action is always a base pose advanced by one step_len along a heading:
//   positive branch: base = the best positively rewarded candidate, heading = its theta;
//   negative branch: base = own pose minus the rejected step, heading = theta + U(-dmax, dmax).
// A node rewarded 0 is trained: frozen, and no longer a candidate for its neighbours.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/rng.h"
#include "beckon/status.h"
#include "beckon/types.h"

namespace beckon {

/// Neighbourhood radius (paper §IV-B; kNN: k = 1, 3, 5).
enum class Radius : std::uint8_t {
  kSmall,   ///< {s}
  kMedium,  ///< {s} + linked neighbours within their mean distance from s (INTERPRETED)
  kLarge,   ///< {s} + every linked neighbour
};
inline constexpr std::size_t kRadiusCount = 3;

/// Heading of a fresh entry's first step (spec §3, INTERPRETED).
enum class InitHeading : std::uint8_t {
  kZero,    ///< default: theta0 = 0 (Algorithm 2)
  kRandom,  ///< option: theta0 ~ U(-pi, pi] per entry, drawn when the entry is created
};

struct LearnerConfig {
  /// Length of one step in turtlesim units; also the goal tolerance (paper: 0.1). (0, 10].
  float step_len = 0.1F;
  /// Half-width of the angular correction in radians (INTERPRETED: 40 deg). [0, pi].
  float delta_max_rad = 0.6981317F;
  Radius radius = Radius::kLarge;
  /// Also require Q_b >= Q_s of a positive candidate (a strict reading of "higher valued").
  bool strict_q = false;
  /// A trained entry whose performed action misses (reward != 0) resumes learning (r = -1).
  bool retrain_on_miss = false;
  InitHeading init_heading = InitHeading::kZero;
  /// k of the kNN learner for small, medium and large; each 1..kMaxK.
  std::uint8_t knn_k[kRadiusCount] = {1, 3, 5};
  std::uint8_t reserved = 0;  ///< explicit padding

  Status Validate() const;
};
static_assert(sizeof(LearnerConfig) == 16, "LearnerConfig has no implicit padding");

inline constexpr std::size_t kMaxK = 16;

/// Which rule produced a decision.
enum class Branch : std::uint8_t {
  kTrained,  ///< the reference entry is trained: its action, unchanged
  kExtend,   ///< positive branch, eq. (3): best candidate extended by one step
  kCorrect,  ///< negative branch: the rejected step retaken at a corrected angle
};

/// The outcome of a decision: what to perform, and where it was derived from.
struct Decision {
  Pose action;  ///< the configuration to perform, relative to the start pose
  Pose base;    ///< the configuration it was derived from (for the reward rule)
  NodeIndex node = kNoNode;    ///< reference entry s
  NodeIndex source = kNoNode;  ///< entry whose pose was extended (kExtend), else s
  Branch branch = Branch::kTrained;
  std::uint8_t reserved[3] = {};  ///< explicit padding: copies never carry stray bytes
};
static_assert(sizeof(Decision) == 32, "Decision has no implicit padding");

/// Capacity-erased view of an action table.
struct ActionView {
  Pose* pose;
  Reward* reward;
  std::size_t capacity;
};

namespace actions {
/// Resets entry i to the Algorithm 2 start: (0, 0, theta0), reward unset.
void ResetEntry(const ActionView& v, std::size_t i, const LearnerConfig& config, Rng& rng);

/// The decision for reference s over the neighbourhood members[0..count) (s included).
/// Draws from rng only on the negative branch.
Decision Propose(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count,
                 const LearnerConfig& config, Rng& rng);

/// Records reward r for decision d ("observe and record the reward").
void Commit(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config);
}  // namespace actions

/// Q of a pose: the length of its (x, y) vector.
float QValue(const Pose& p);

/// Per-entry learner state for kCapacity entries.
template <std::size_t kCapacity>
class ActionTable {
 public:
  static constexpr std::size_t capacity() { return kCapacity; }
  ActionView view() { return {pose_, reward_, kCapacity}; }
  const Pose& pose(std::size_t i) const { return pose_[i]; }
  Reward reward(std::size_t i) const { return reward_[i]; }
  float q(std::size_t i) const { return QValue(pose_[i]); }
  bool trained(std::size_t i) const { return reward_[i] == Reward::kDone; }

 private:
  Pose pose_[kCapacity] = {};
  Reward reward_[kCapacity] = {};
};

/// A neighbourhood: the reference entry first, then the other members in ascending order.
template <std::size_t kCapacity>
struct Neighbourhood {
  NodeIndex member[kCapacity] = {};
  std::size_t count = 0;
};

}  // namespace beckon
