#pragma once
// Internal: the capacity-erased view of an action table and the learner's steps compiled once
// over it (actions.cc). Only the core's own sources and white-box tests use these; the public
// API is ActionTable and the models (beckon/actions.h, beckon/models.h).

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "beckon/rng.h"
#include "beckon/types.h"

namespace beckon {

struct LearnerConfig;
struct Decision;
struct Region;
struct RefusedShown;

/// Capacity-erased view of an action table, built per call; never stored. ActionView writes,
/// ConstActionView (what a const table gives) only reads; an ActionView converts to one.
template <bool kConst>
struct BasicActionView {
  template <class T>
  using Ptr = std::conditional_t<kConst, const T*, T*>;
  Ptr<Pose> pose;
  Ptr<Reward> reward;
  Ptr<float> step;            ///< length of the entry's last step (step_len when fresh)
  Ptr<std::uint8_t> search;   ///< kRejectionMask | kAdoptionRefused
  Ptr<std::uint32_t> stamp;   ///< clock value of the entry's last +1 or 0 (0: never)
  Ptr<std::uint32_t> clock;   ///< the table's count of +1 and 0 rewards
  Ptr<std::uint16_t> tried;   ///< kTaught: the world cells (TaughtCell) whose taught action s tried
  Ptr<Region> region;         ///< kRegion: the box the entry's goal can still lie in
  Ptr<RefusedShown> refused;  ///< kRegion: the refused adoption the robot showed last (one per table)
  std::size_t capacity;

  template <bool kC = kConst, std::enable_if_t<!kC, int> = 0>
  operator BasicActionView<true>() const {  // implicit by design: writable -> read-only
    return {pose, reward, step, search, stamp, clock, tried, region, refused, capacity};
  }
};
using ActionView = BasicActionView<false>;
using ConstActionView = BasicActionView<true>;

namespace actions {
/// kTaught: the cell of the world an action lies in, 0..15 (a 4 x 4 grid over the square of
/// world_half_extent, 8 units when unbounded); two taught actions in one cell count as one.
unsigned TaughtCell(const Pose& action, const LearnerConfig& config);

/// Resets entry i to the Algorithm 2 start: (0, 0, theta0), reward unset.
void ResetEntry(const ActionView& v, std::size_t i, const LearnerConfig& config, Rng& rng);

/// Whether entry s would adopt a trained action now (spread on, s fresh or last rewarded +1,
/// no adoption refused): the model then looks for one in s's cluster.
bool WantsAdoption(const ActionView& v, NodeIndex s, const LearnerConfig& config);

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
