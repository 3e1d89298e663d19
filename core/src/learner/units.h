#pragma once
// Internal to core/src: the learner's units, each in its own source file, and the points where
// they enter the paper's learner. actions.cc composes them into Propose and Commit.
//
//   paper.cc      the paper's learner (algorithm.md §3-§4): eq. (3), the negative branch, the record
//   monotone      (inline below) judged against the node's own pose; a -1 keeps the pose
//   steps.cc      step adaptation: the step grows after a +1, shrinks after a -1
//   alternate.cc  the alternating heading search: +d, -d, +2d, ... after rejections in a row
//   region.cc     the region search: a box the goal can lie in, cut by every answer
//   shown.cc      the refused-end base: a refused adoption's end is what the next answer compares with
//   spread.cc     adoption of a trained action: from the GNG cluster (adopt) or the taught cells (taught)
//   walk.cc       a cluster's newest walk, continued by its other nodes (Decision::follows)
//
// Every unit is compiled only with its switch (BECKON_WITH_<UNIT>, config.h); a point of entry
// whose unit is compiled out is an inline function that gives the paper's value.

#include <cstddef>
#include <cstdint>

#include "beckon/actions.h"
#include "beckon/internal/action_view.h"
#include "beckon/rng.h"
#include "beckon/types.h"

namespace beckon {
namespace actions {

/// v in [lo, hi]: lo for a NaN below... (v < lo ? lo : v > hi ? hi : v). One copy: flash.
float Clamp(float v, float lo, float hi);

namespace paper {
/// eq. (3)'s candidate: the member last rewarded +1 with the highest Q (ties: s, then the
/// lowest index; strict_q: not below s's Q); s itself on a fresh entry's first try; else kNoNode.
NodeIndex BestCandidate(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count,
                        const LearnerConfig& config);
/// The paper's decision for untrained s over members[0..count): the positive or the negative branch.
Decision Step(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count, const LearnerConfig& config,
              Rng& rng);
/// "Observe and record the reward" of a decision Step made: reward and pose of d.node.
void Record(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config);
}  // namespace paper

namespace units {

// --- monotone: what a reward is judged against, and what a -1 leaves ----------------------
/// Whether the reward compares with the node's own pose and a rejected attempt keeps it.
inline bool KeepsOwnPose(const LearnerConfig& config) {
#if BECKON_WITH_MONOTONE
  return config.rule == UpdateRule::kMonotone;
#else
  (void)config;
  return false;
#endif
}

// --- steps: the length of s's next step, and of its last one --------------------------------
#if BECKON_WITH_STEPS
float NextStep(const ActionView& v, NodeIndex s, const LearnerConfig& config);
inline float LastStep(const ActionView& v, NodeIndex s, const LearnerConfig& /*config*/) { return v.step[s]; }
/// The step a decision records (Commit).
inline void RecordStep(const ActionView& v, NodeIndex s, float step) { v.step[s] = step; }
#else
inline float NextStep(const ActionView& /*v*/, NodeIndex /*s*/, const LearnerConfig& config) { return config.step_len; }
inline float LastStep(const ActionView& /*v*/, NodeIndex /*s*/, const LearnerConfig& config) { return config.step_len; }
inline void RecordStep(const ActionView& /*v*/, NodeIndex /*s*/, float /*step*/) {}
#endif

// --- alternate: the correction of the negative branch ---------------------------------------
#if BECKON_WITH_ALTERNATE
float Correction(const ActionView& v, NodeIndex s, const LearnerConfig& config, Rng& rng);
/// Where the current run of rejections falls in its sweep: 0 at the start of each sweep.
unsigned SweepPosition(const ActionView& v, NodeIndex s, const LearnerConfig& config);
#else
inline float Correction(const ActionView& /*v*/, NodeIndex /*s*/, const LearnerConfig& config, Rng& rng) {
  return rng.Uniform(-config.delta_max_rad, config.delta_max_rad);
}
#endif
/// The rejections in a row of s after reward r (alternate keeps the count; saturating).
inline void CountRejection(const ActionView& v, NodeIndex s, Reward r) {
#if BECKON_WITH_ALTERNATE
  const std::uint8_t n = v.rejections[s];
  v.rejections[s] = r == Reward::kBad ? static_cast<std::uint8_t>(n < kRejectionMask ? n + 1U : n) : 0U;
#else
  (void)v;
  (void)s;
  (void)r;
#endif
}
inline void ClearRejections(const ActionView& v, NodeIndex s) {
#if BECKON_WITH_ALTERNATE
  v.rejections[s] = 0U;
#else
  (void)v;
  (void)s;
#endif
}

}  // namespace units

#if BECKON_WITH_REGION
namespace region {
/// Whether the config searches by region (the neighbourhood, dmax and the step factors unused).
inline bool On(const LearnerConfig& config) { return config.search == HeadingSearch::kRegion; }
/// The decision of untrained s from base (its own pose, or the refused end it showed last).
Decision Step(const ActionView& v, NodeIndex s, const Pose& base, const LearnerConfig& config);
/// After the answer r to decision d: s's box, cut (from `from`'s box: the followed node's when
/// d follows a walk).
void Answer(const ActionView& v, NodeIndex s, NodeIndex from, const Decision& d, Reward r, const LearnerConfig& config);
/// A trained node that missed: its goal can be anywhere again.
inline void Forget(const ActionView& v, NodeIndex s) { v.region[s] = kWholeWorld; }
}  // namespace region
#endif

#if BECKON_WITH_SHOWN
namespace shown {
/// The refused end s showed last, if the refused-end base applies (region search); else null.
inline const Pose* Base(const ActionView& v, NodeIndex s, const LearnerConfig& config) {
  return config.search == HeadingSearch::kRegion && v.shown->set && v.shown->node == s ? &v.shown->action : nullptr;
}
/// What the person saw: written whole after every reward.
inline void Remember(const ActionView& v, const Decision& d, Reward r) {
  RefusedShown& shown = *v.shown;
  shown.action = d.action;
  shown.node = d.node;
  shown.set = d.branch == Branch::kAdopt && r == Reward::kBad;
}
}  // namespace shown
#endif

#if BECKON_WITH_WALK
namespace walk {
/// Whether s continues the walk of `follow` (spread on; follow answered, untrained, newer than s).
bool Follows(const ActionView& v, NodeIndex s, NodeIndex follow, const LearnerConfig& config);
/// Stamps the node whose walk a reward moved on (an improvement; under kNearest and kShared any answer).
void Stamp(const ActionView& v, NodeIndex node, Reward r, const LearnerConfig& config);
}  // namespace walk
#endif

#if BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT
namespace spread {
/// Commit of an adoption (d.branch == kAdopt).
void Answer(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config);
}  // namespace spread
#endif

}  // namespace actions
}  // namespace beckon
