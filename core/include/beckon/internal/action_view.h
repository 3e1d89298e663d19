#pragma once
// Internal: the capacity-erased view of an action table and the learner's steps compiled once
// over it (actions.cc). Only the core's own sources and white-box tests use these; the public
// API is ActionTable and the models (beckon/actions.h, beckon/models.h).

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "beckon/config.h"
#include "beckon/rng.h"
#include "beckon/types.h"

namespace beckon {

struct LearnerConfig;
struct Decision;
struct Region;
struct RefusedShown;

/// Capacity-erased view of an action table, built per call; never stored. ActionView writes,
/// ConstActionView (what a const table gives) only reads; an ActionView converts to one. The
/// paper's state, then each compiled unit's (config.h's switches; a unit left out has no member).
template <bool kConst>
struct BasicActionView {
  template <class T>
  using Ptr = std::conditional_t<kConst, const T*, T*>;
  Ptr<Pose> pose;
  Ptr<Reward> reward;
#if BECKON_WITH_STEPS
  Ptr<float> step;  ///< [steps] length of the entry's last step (step_len when fresh)
#endif
#if BECKON_WITH_ALTERNATE
  Ptr<std::uint8_t> rejections;  ///< [alternate] rejections in a row (<= kRejectionMask)
#endif
#if BECKON_WITH_ADOPT
  Ptr<std::uint8_t> adoption_refused;  ///< [adopt] 1: an adoption was refused (none again)
#endif
#if BECKON_WITH_WALK
  Ptr<std::uint32_t> stamp;  ///< [walk] clock value of the entry's last +1 or 0 (0: never)
  Ptr<std::uint32_t> clock;  ///< [walk] the table's count of stamps
#endif
#if BECKON_WITH_TAUGHT
  Ptr<std::uint16_t> tried;  ///< [taught] the world cells (TaughtCell) whose taught action s tried
#endif
#if BECKON_WITH_REGION
  Ptr<Region> region;  ///< [region] the box the entry's goal can still lie in
#endif
#if BECKON_WITH_SHOWN
  Ptr<RefusedShown> shown;  ///< [shown] the refused adoption the robot showed last (one per table)
#endif
  std::size_t capacity;

  template <bool kC = kConst, std::enable_if_t<!kC, int> = 0>
  operator BasicActionView<true>() const {  // implicit by design: writable -> read-only
    BasicActionView<true> v{};
    v.pose = pose;
    v.reward = reward;
#if BECKON_WITH_STEPS
    v.step = step;
#endif
#if BECKON_WITH_ALTERNATE
    v.rejections = rejections;
#endif
#if BECKON_WITH_ADOPT
    v.adoption_refused = adoption_refused;
#endif
#if BECKON_WITH_WALK
    v.stamp = stamp;
    v.clock = clock;
#endif
#if BECKON_WITH_TAUGHT
    v.tried = tried;
#endif
#if BECKON_WITH_REGION
    v.region = region;
#endif
#if BECKON_WITH_SHOWN
    v.shown = shown;
#endif
    v.capacity = capacity;
    return v;
  }
};
using ActionView = BasicActionView<false>;
using ConstActionView = BasicActionView<true>;

namespace actions {
#if BECKON_WITH_TAUGHT
/// [taught] The cell of the world an action lies in, 0..15 (a 4 x 4 grid over the square of
/// world_half_extent, 8 units when unbounded); two taught actions in one cell count as one.
unsigned TaughtCell(const Pose& action, const LearnerConfig& config);
#endif

#if BECKON_WITH_SHARE
/// [share] After the answer r to decision d: a refused adoption under Spread::kShared marks its
/// cell tried for every entry of near[0..count) not done (share.cc); else nothing.
void ShareRefusal(const ActionView& v, const Decision& d, Reward r, const NodeIndex* near, std::size_t count,
                  const LearnerConfig& config);
#endif

/// Resets entry i to the Algorithm 2 start: (0, 0, theta0), reward unset.
void ResetEntry(const ActionView& v, std::size_t i, const LearnerConfig& config, Rng& rng);

/// Entry `to` becomes a copy of entry `from` (every unit's state; GngGrowth::kGrow's new node).
void CopyEntry(const ActionView& v, std::size_t from, std::size_t to);

/// Whether entry s would adopt a trained action now (spread on, s fresh or last rewarded +1,
/// no adoption refused): the model then looks for one in s's cluster.
#if BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT
bool WantsAdoption(const ActionView& v, NodeIndex s, const LearnerConfig& config);
#endif

/// What the model found in s's cluster for spread (kNoNode: nothing).
struct ClusterHint {
  NodeIndex adopt = kNoNode;   ///< the trained entry s should try as it is (if WantsAdoption)
  NodeIndex follow = kNoNode;  ///< the untrained entry with the newest stamp, if newer than s's
};

/// The decision for reference s over the neighbourhood members[0..count) (s included).
/// Draws from rng only on the negative branch with kRandom search.
Decision Propose(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count,
                 const ClusterHint& hint, const LearnerConfig& config, Rng& rng);

/// Records reward r for decision d ("observe and record the reward").
void Commit(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config);
}  // namespace actions

}  // namespace beckon
