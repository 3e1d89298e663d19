#pragma once
// Spec §3-§4: the action learner (Algorithm 2, eq. 3, the "turtle-step" reading).
//
// Every entry (a GNG node or a kNN memory entry) carries an action pose (x, y, theta)
// relative to the start pose, its last reward, the length of its last step and a count of
// its consecutive rejections. Q = |(x, y)| is derived, never stored.
// A performed action is always a base pose advanced by one step along a heading:
//   positive branch: base = the best positively rewarded candidate, heading = its theta;
//   negative branch: base = own pose minus the rejected step, heading = theta + U(-dmax, dmax).
// A node rewarded 0 is trained: frozen, and no longer a candidate for its neighbours.
//
// Beyond the paper, each its own unit (core/src/learner/, units.h), compiled in with its
// switch (config.h: BECKON_WITH_<FEATURE>; features.h) and chosen by these config fields; the
// defaults are the spec's:
//   rule kMonotone   [monotone] the reward compares with the node's own pose, and a rejected
//                    attempt is never stored as the pose (only r = -1 and the rejected heading);
//   spread           [adopt, taught, nearest] a fresh node first tries the action of a trained
//                    node (branch kAdopt): the nearest of its cluster (kNeighbours, kComponent),
//                    or every taught action, nearest taught node to the input first, each cell
//                    of the world once (kTaught; kNearest among the nodes nearest the input);
//                    [walk] with any spread an untrained node continues the walk of its
//                    cluster's most recently improved node (Decision::follows), so a cluster
//                    learns as one walk instead of one walk per node;
//   step_growth /    [steps] the step grows after a +1 and shrinks after a -1 (Rprop-style),
//   step_shrink      within [step_min, step_max];
//   search kAlternate [alternate] after a -1 the heading turns +d, -2d, +3d, ... (net +d, -d,
//                    +2d, ...) instead of a random draw;
//   search kRegion   [region] no heading at all: every entry keeps the box of the world its goal
//                    can still lie in; a +1 or -1 says on which side of the bisector of base and
//                    action the goal lies, so the box is cut to that side, and the next action
//                    halves the box along its longer side (a cutting-plane search). It uses
//                    neither the neighbourhood's members nor delta_max nor the step factors: a
//                    config that sets them with it is refused (Validate);
//                    [shown] with a spread, a refused adoption's end is the next answer's base;
//   world_half_extent actions are clamped to the square the robot can reach;
//   retrain_on_miss  a trained node whose action misses learns again.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/features.h"
#include "beckon/internal/action_view.h"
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

/// What the medium GNG radius adds to {s} (algorithm.md §4 and its alternatives; d = distance from s).
enum class MediumRule : std::uint8_t {
  kLinkedMean,  ///< default (INTERPRETED): linked neighbours with d <= their mean d
  kEdgeMean,    ///< option: linked neighbours with d <= the network's mean edge length
  kAllWithin,   ///< option: every node, linked or not, with d <= the linked neighbours' mean d
};

/// Heading of a fresh entry's first step (algorithm.md §3, INTERPRETED).
enum class InitHeading : std::uint8_t {
  kZero,    ///< default: theta0 = 0 (Algorithm 2)
  kRandom,  ///< option: theta0 ~ U(-pi, pi] per entry, drawn when the entry is created
};

/// How a reward is judged and recorded (algorithm.md §3, the monotone rule).
enum class UpdateRule : std::uint8_t {
  kPaper,     ///< default: algorithm.md §3, a borrowed step is judged against the borrowed base
  kMonotone,  ///< option: judged against the node's own pose; a -1 never moves the pose
};

/// Where a fresh node looks for a trained action to adopt (algorithm.md §3, few-reward teaching).
enum class Spread : std::uint8_t {
  kNone,        ///< default: the paper (a trained node is no candidate for anyone)
  kNeighbours,  ///< its GNG neighbours (kNN: its k nearest)
  kComponent,   ///< its connected GNG component, nearest in hops first (kNN: its k nearest)
  kTaught,      ///< every taught action, nearest taught node to the input first, each tried once
  /// kTaught's adoption, and the walk to follow is the newest among the kFollowNearest nodes
  /// nearest to the input in descriptor space, not among the GNG neighbours of s: under a
  /// descriptor that separates gestures, one gesture's nodes then search as one.
  kNearest,
  /// kNearest's walk (the newest among the kFollowNearest nodes nearest to the input) with
  /// kTaught's adoption (every taught node, nearest to the input first), and a refused
  /// adoption is shared: the untrained among those nearest nodes that lie nearer to the input
  /// than to the refused node never try that cell either
  /// (learner/share.cc). One gesture's nodes then search, and refuse, as one.
  kShared,
};
/// kNearest: how many of the nodes nearest to the input may carry the walk a decision follows.
/// (A macro too, so that --spread's help in beckon/options.h spells the number it uses.)
#define BECKON_FOLLOW_NEAREST 16
inline constexpr std::size_t kFollowNearest = BECKON_FOLLOW_NEAREST;
/// Whether spread s adopts taught actions, each cell once (kTaught, kNearest and kShared).
constexpr bool AdoptsTaught(Spread s) {
  return s == Spread::kTaught || (BECKON_WITH_NEAREST && s == Spread::kNearest) || (BECKON_WITH_SHARE && s == Spread::kShared);
}
/// Whether spread s follows the walk of the nodes nearest to the input (kNearest, kShared).
constexpr bool FollowsNearest(Spread s) { return s == Spread::kNearest || s == Spread::kShared; }

/// The heading of the negative branch.
enum class HeadingSearch : std::uint8_t {
  kRandom,     ///< default: theta + U(-delta_max, delta_max) (the paper)
  kAlternate,  ///< option: the k-th rejection in a row turns by (-1)^(k+1) k delta_max
  /// option: a cutting-plane search over the box the goal can lie in (region_settle,
  /// region_widen); needs a world (world_half_extent > 0); the neighbourhood is not used.
  kRegion,
};

inline constexpr float kDefaultDeltaMaxRad = 0.6981317F;  ///< 40 degrees
inline constexpr float kDefaultStepMax = 10.0F;
inline constexpr float kDefaultRegionSettle = 0.2F;
inline constexpr float kDefaultRegionWiden = 16.0F;
/// The few-rewards preset's region_widen: a settled box whose centre is not done grows to 12.8
/// units around it (clamped to the world: most of turtlesim's 11.09), so a goal a wrong answer
/// cut off is back in the box after one miss, not after a slow climb out of boxes of 3.2 units
/// (docs/results.md).
inline constexpr float kFewRewardsRegionWiden = 64.0F;

struct LearnerConfig {
  // --- the paper's learner (algorithm.md §3-§4) ---------------------------------------------------
  /// Length of a fresh entry's first step in turtlesim units; with step_growth and
  /// step_shrink 1 the length of every step (paper: 0.1). (0, 10].
  float step_len = 0.1F;
  /// Half-width of the angular correction in radians (INTERPRETED: 40 deg). [0, pi].
  /// Not with the region search (which has no heading): the default there.
  float delta_max_rad = kDefaultDeltaMaxRad;
  Radius radius = Radius::kLarge;
  /// Also require Q_b >= Q_s of a positive candidate (a strict reading of "higher valued").
  /// Not with the region search.
  bool strict_q = false;
  /// Beyond the paper: a trained entry whose performed action misses (reward != 0) resumes
  /// learning (r = -1).
  bool retrain_on_miss = false;
  InitHeading init_heading = InitHeading::kZero;
  /// k of the kNN learner for small, medium and large; each 1..kMaxK.
  std::uint8_t knn_k[kRadiusCount] = {1, 3, 5};
  // --- the units beyond the paper (each needs its feature: features.h) --------------------
  UpdateRule rule = UpdateRule::kPaper;  ///< [monotone]
  Spread spread = Spread::kNone;         ///< [adopt, taught, nearest; walk]
  HeadingSearch search = HeadingSearch::kRandom;  ///< [alternate, region]
  /// GNG only: kNN's medium is k = knn_k[1]. Spec §4's alternatives; not with the region search.
  MediumRule medium = MediumRule::kLinkedMean;
  std::uint8_t reserved = 0;  ///< explicit padding
  /// [steps] Step factor after a +1, [1, 4] (1: fixed steps, the paper). 1 with the region search.
  float step_growth = 1.0F;
  /// [steps] Step factor after a -1, [0.05, 1] (1: fixed steps, the paper). 1 with the region search.
  float step_shrink = 1.0F;
  /// Bounds of an adapted step, turtlesim units: 0 < step_min <= step_len <= step_max <= 10.
  /// The region search moves at least 2 x step_min; its step_max is the default.
  float step_min = 0.001F;
  float step_max = kDefaultStepMax;
  /// Actions are clamped to |x|, |y| <= this (turtlesim units; turtlesim's world seen from
  /// the spawn is 5.544445). 0: unbounded (the paper). [0, 1000].
  float world_half_extent = 0.0F;
  /// [region] A box whose longer side is at most this is settled, and its centre is tried
  /// (turtlesim units). [0.01, 10]. The default without the region search.
  float region_settle = kDefaultRegionSettle;
  /// [region] A settled box whose centre was not "done" grows to region_widen x region_settle
  /// around that centre, so that a wrong answer that cut the goal off is undone. [1, 64]. The
  /// default without the region search.
  float region_widen = kDefaultRegionWiden;

  /// kOk; kInvalidConfig for a field out of its range or units combined meaninglessly (the
  /// region search with a heading, step factors, medium rule or strict_q; region settings
  /// without the region search; the region search without a world); kUnsupportedFeature for
  /// a feature this build lacks (RequiredFeatures).
  Status Validate() const;
};
static_assert(sizeof(LearnerConfig) == 48, "LearnerConfig has no implicit padding");

/// The features a learner config uses (features.h): what its rule, spread, search and step
/// factors need. The paper's config needs none. Inline: a build's Validate keeps only the
/// tests of the features it lacks.
constexpr FeatureSet RequiredFeatures(const LearnerConfig& l) {
  unsigned f = 0U;
  if (l.rule == UpdateRule::kMonotone) f |= Bit(Feature::kMonotone);
  if (l.step_growth != 1.0F || l.step_shrink != 1.0F) f |= Bit(Feature::kSteps);
  if (l.search == HeadingSearch::kAlternate) f |= Bit(Feature::kAlternate);
  if (l.search == HeadingSearch::kRegion) f |= Bit(Feature::kRegion);
  if (l.spread != Spread::kNone) f |= Bit(Feature::kWalk);
  if (l.spread == Spread::kNeighbours || l.spread == Spread::kComponent) f |= Bit(Feature::kAdopt);
  if (l.spread == Spread::kTaught || FollowsNearest(l.spread)) f |= Bit(Feature::kTaught);
  if (FollowsNearest(l.spread)) f |= Bit(Feature::kNearest) | Bit(Feature::kStatistics);
  if (l.spread == Spread::kShared) f |= Bit(Feature::kShare);
  if (l.search == HeadingSearch::kRegion && l.spread != Spread::kNone) f |= Bit(Feature::kShown);
  return static_cast<FeatureSet>(f);
}

/// The region search ignores these fields; a region config keeps them at their defaults (what
/// a model image of an older version held there is dropped: LearnerConfig::Validate refuses
/// anything else). Returns l unchanged without the region search.
LearnerConfig WithoutUnusedFields(LearnerConfig l);

/// turtlesim's world seen from the spawn pose: (11.0889 - 5.544445) units to every wall.
inline constexpr float kTurtlesimHalfExtent = 5.544445F;

/// The few-rewards preset (`beckon teach`'s default; docs/results.md measures it): the monotone
/// rule, spread of what was taught (kTaught) and of the walks of GNG neighbours, the region
/// search (kRegion, first moves of half a 1-unit step, none shorter than 2 x 0.05; a settled box
/// not done grows to 12.8 units) inside turtlesim's world, and a trained node that misses
/// learns again. Radius and knn_k are the
/// defaults. Features: monotone, taught, walk, region, shown.
constexpr LearnerConfig FewRewardsLearner() {
  LearnerConfig l;
  l.rule = UpdateRule::kMonotone;
  l.spread = Spread::kTaught;
  l.search = HeadingSearch::kRegion;
  l.step_len = 1.0F;
  l.step_min = 0.05F;
  l.world_half_extent = kTurtlesimHalfExtent;
  l.region_widen = kFewRewardsRegionWiden;
  l.retrain_on_miss = true;
  return l;
}

/// The walk the few-rewards preset's region search replaced, for a heading search (`--preset
/// few-rewards --search alternate`: the alternating search in 90 degree turns): steps from 1
/// unit x1.5 after a +1 and x0.5 after a -1 within [0.05, 4], delta_max 90 degrees. Sets the
/// walk's fields, not the search, and the region search's widening back to its default (a walk
/// has no box). Features: steps besides l's.
constexpr LearnerConfig WithFewRewardsWalk(LearnerConfig l) {
  l.delta_max_rad = 1.5707964F;
  l.step_len = 1.0F;
  l.step_growth = 1.5F;
  l.step_shrink = 0.5F;
  l.step_min = 0.05F;
  l.step_max = 4.0F;
  l.region_widen = kDefaultRegionWiden;
  return l;
}

inline constexpr std::size_t kMaxK = 16;

/// Which rule produced a decision.
enum class Branch : std::uint8_t {
  kTrained,  ///< the reference entry is trained: its action, unchanged
  kExtend,   ///< positive branch, eq. (3): best candidate extended by one step
  kCorrect,  ///< negative branch: the rejected step retaken at a corrected angle
  kAdopt,    ///< spread: a trained node's action, as it is
};

/// The outcome of a decision: what to perform, and where it was derived from.
struct Decision {
  Pose action;  ///< the configuration to perform, relative to the start pose
  Pose base;    ///< what the reward compares with: the extended pose (paper), own pose (monotone)
  float step = 0.0F;  ///< length of the step taken (0 for kTrained and kAdopt)
  NodeIndex node = kNoNode;    ///< reference entry s
  NodeIndex source = kNoNode;  ///< entry whose pose was extended or adopted, else s
  Branch branch = Branch::kTrained;
  /// Spread: the decision continues the walk of `source`, the cluster's most recently
  /// improved entry; a -1 is that entry's rejection (its search goes on), a +1 moves s there.
  bool follows = false;
  std::uint8_t reserved[2] = {};  ///< explicit padding: copies never carry stray bytes
};
static_assert(sizeof(Decision) == 36, "Decision has no implicit padding");

/// "trained", "extend", "correct", "adopt".
const char* BranchName(Branch b);
/// The spellings of beckon/options.h (kSpread, kSearch, kMedium): the names `--spread`,
/// `--search` and `--medium` take.
const char* SpreadName(Spread s);
const char* HeadingSearchName(HeadingSearch s);
const char* MediumRuleName(MediumRule m);

/// [region] The box of the world an entry's goal can still lie in, in units of
/// world_half_extent / kRegionUnits (so the whole world is -kRegionUnits..kRegionUnits on
/// both axes). Stored rounded outwards: the box never loses a point of the true region.
struct Region {  // a plain aggregate: a table's regions start as zero bytes, like its other arrays
  std::int16_t x_lo;
  std::int16_t x_hi;
  std::int16_t y_lo;
  std::int16_t y_hi;
};
static_assert(sizeof(Region) == 8, "Region has no padding");
inline constexpr std::int16_t kRegionUnits = 32767;
inline constexpr Region kWholeWorld{-kRegionUnits, kRegionUnits, -kRegionUnits, kRegionUnits};

/// [shown] The end the robot last showed, when it was an adoption the teacher refused. A person
/// judges the next performance against the end they saw last, and a refused taught action ends
/// far from the node's own pose: the node's next region decision takes that end as its base, so
/// an answer is read against what the person compared with. Transient, like a pending decision:
/// Init and loading an image clear it, and the image does not keep it (after a restart the
/// person has seen nothing). Zero bytes before the first reward, so a static table stays in
/// .bss; action and node are the last decision's, meaningful only when set.
struct RefusedShown {
  Pose action;
  NodeIndex node;  ///< whose adoption was refused
  bool set;
};

/// [alternate] Consecutive rejections are counted up to this (saturating); the model image
/// keeps the count in bits 0-6 of an entry's search byte and [adopt]'s refusal in bit 7.
inline constexpr std::uint8_t kRejectionMask = 0x7FU;
inline constexpr std::uint8_t kAdoptionRefused = 0x80U;

/// Q of a pose: the length of its (x, y) vector.
float QValue(const Pose& p);

/// Per-entry learner state for kCapacity entries: the paper's (an action pose and the last
/// reward per entry), and beside it the state of each unit this build compiled in, its own
/// arrays (a unit compiled out has none, and no accessor).
template <std::size_t kCapacity>
class ActionTable {
 public:
  static constexpr std::size_t capacity() { return kCapacity; }
  ActionView view() { return View<ActionView>(*this); }
  ConstActionView view() const { return View<ConstActionView>(*this); }
  /// Every entry back to the Algorithm 2 start, and the clock to 0: an Init'ed model keeps
  /// nothing of what it learned before.
  void Reset(const LearnerConfig& config, Rng& rng) {
    for (std::size_t i = 0; i < kCapacity; ++i) actions::ResetEntry(view(), i, config, rng);
#if BECKON_WITH_WALK
    clock_ = 0;
#endif
#if BECKON_WITH_SHOWN
    shown_.set = false;
#endif
  }
  const Pose& pose(std::size_t i) const { return pose_[i]; }
  Reward reward(std::size_t i) const { return reward_[i]; }
  float q(std::size_t i) const { return QValue(pose_[i]); }
  bool trained(std::size_t i) const { return reward_[i] == Reward::kDone; }
#if BECKON_WITH_STEPS
  float step(std::size_t i) const { return step_[i]; }
#endif
#if BECKON_WITH_ALTERNATE
  std::uint8_t rejections(std::size_t i) const { return rejections_[i]; }
#endif
#if BECKON_WITH_ADOPT
  bool adoption_refused(std::size_t i) const { return adoption_refused_[i] != 0U; }
#endif
#if BECKON_WITH_WALK
  std::uint32_t stamp(std::size_t i) const { return stamp_[i]; }
  std::uint32_t clock() const { return clock_; }
#endif
#if BECKON_WITH_TAUGHT
  std::uint16_t tried(std::size_t i) const { return tried_[i]; }
#endif
#if BECKON_WITH_REGION
  const Region& region(std::size_t i) const { return region_[i]; }
#endif
#if BECKON_WITH_SHOWN
  const RefusedShown& refused() const { return shown_; }
#endif

 private:
  template <class V, class T>
  static V View(T& t) {
    V v{};
    v.pose = t.pose_;
    v.reward = t.reward_;
#if BECKON_WITH_STEPS
    v.step = t.step_;
#endif
#if BECKON_WITH_ALTERNATE
    v.rejections = t.rejections_;
#endif
#if BECKON_WITH_ADOPT
    v.adoption_refused = t.adoption_refused_;
#endif
#if BECKON_WITH_WALK
    v.stamp = t.stamp_;
    v.clock = &t.clock_;
#endif
#if BECKON_WITH_TAUGHT
    v.tried = t.tried_;
#endif
#if BECKON_WITH_REGION
    v.region = t.region_;
#endif
#if BECKON_WITH_SHOWN
    v.shown = &t.shown_;
#endif
    v.capacity = kCapacity;
    return v;
  }

  // The paper's learner.
  Pose pose_[kCapacity] = {};
  Reward reward_[kCapacity] = {};
#if BECKON_WITH_STEPS
  float step_[kCapacity] = {};  // [steps] the length of the entry's last step
#endif
#if BECKON_WITH_ALTERNATE
  std::uint8_t rejections_[kCapacity] = {};  // [alternate] rejections in a row, <= kRejectionMask
#endif
#if BECKON_WITH_ADOPT
  std::uint8_t adoption_refused_[kCapacity] = {};  // [adopt] 1: an adoption was refused
#endif
#if BECKON_WITH_WALK
  std::uint32_t stamp_[kCapacity] = {};  // [walk] the clock at the entry's last improvement (0: never)
  std::uint32_t clock_ = 0;
#endif
#if BECKON_WITH_TAUGHT
  std::uint16_t tried_[kCapacity] = {};  // [taught] the cells (TaughtCell) whose taught action the entry tried
#endif
#if BECKON_WITH_REGION
  Region region_[kCapacity] = {};  // [region] the box the entry's goal can still lie in
#endif
#if BECKON_WITH_SHOWN
  RefusedShown shown_ = {};  // [shown] one per table
#endif
};

/// A neighbourhood: the reference entry first, then the other members in ascending order.
template <std::size_t kCapacity>
struct Neighbourhood {
  NodeIndex member[kCapacity] = {};
  std::size_t count = 0;
};

}  // namespace beckon
