// The learner: the paper's (learner/paper.cc) and the units beyond it (learner/*.cc, units.h),
// composed into the two calls of the action table, Propose and Commit; the config's checks.
#include "beckon/actions.h"

#include <cmath>

#include "beckon/math.h"
#include "beckon/options.h"
#include "learner/units.h"

namespace beckon {

namespace {
// v in [lo, hi] (false for NaN). Out of line: Validate's many ranges share one copy.
__attribute__((noinline)) bool Within(float v, float lo, float hi) { return v >= lo && v <= hi; }
template <class E>
bool AtMost(E v, E last) {
  return static_cast<unsigned>(v) <= static_cast<unsigned>(last);
}
}  // namespace

LearnerConfig WithoutUnusedFields(LearnerConfig l) {
  const LearnerConfig defaults;
  if (l.search == HeadingSearch::kRegion) {
    l.delta_max_rad = defaults.delta_max_rad;
    l.step_growth = defaults.step_growth;
    l.step_shrink = defaults.step_shrink;
    l.step_max = l.step_len > defaults.step_max ? l.step_len : defaults.step_max;
    l.strict_q = defaults.strict_q;
    l.medium = defaults.medium;
  } else {
    l.region_settle = defaults.region_settle;
    l.region_widen = defaults.region_widen;
  }
  return l;
}

Status LearnerConfig::Validate() const {
  using namespace options;  // the values and the bounds the CLI shares (beckon/options.h)
  bool ok = step_len > 0.0F && Within(step_len, 0.0F, 10.0F) && Within(delta_max_rad, 0.0F, kPi);
  ok = ok && AtMost(radius, kLastOf<kRadius>) && AtMost(init_heading, kLastOf<kInitHeading>);
  for (std::uint8_t k : knn_k) ok = ok && k >= 1U && k <= kMaxK;
  ok = ok && AtMost(rule, kLastOf<kRule>) && AtMost(spread, kLastOf<kSpread>) && AtMost(search, kLastOf<kSearch>) &&
       AtMost(medium, kLastOf<kMedium>);
  ok = ok && Within(step_growth, Float(kStepGrowthBounds.lo), Float(kStepGrowthBounds.hi)) &&
       Within(step_shrink, Float(kStepShrinkBounds.lo), Float(kStepShrinkBounds.hi));
  ok = ok && step_min > 0.0F && step_min <= step_len && Within(step_max, step_len, 10.0F);
  ok = ok && Within(world_half_extent, 0.0F, 1000.0F) &&
       Within(region_settle, Float(kRegionSettleBounds.lo), Float(kRegionSettleBounds.hi)) &&
       Within(region_widen, Float(kRegionWidenBounds.lo), Float(kRegionWidenBounds.hi));
  ok = ok && (search != HeadingSearch::kRegion || world_half_extent > 0.0F);  // a box needs a world
  if (!ok) return Status::kInvalidConfig;
  // Units combined meaninglessly: the region search has no heading, no step factors and no use
  // for the neighbourhood's members; the region settings belong to the region search alone.
  // Each such field must keep its default (exactly: a config is compared bit for bit).
  // (What WithoutUnusedFields resets; step_len <= 10, so a region config's step_max is 10.)
  const LearnerConfig d;
  const bool meaningful = search == HeadingSearch::kRegion
                              ? delta_max_rad == d.delta_max_rad && step_growth == 1.0F && step_shrink == 1.0F &&
                                    step_max == d.step_max && strict_q == d.strict_q && medium == d.medium
                              : region_settle == d.region_settle && region_widen == d.region_widen;
  if (!meaningful) return Status::kInvalidConfig;
  if ((RequiredFeatures(*this) & ~kCompiledFeatures) != 0U) return Status::kUnsupportedFeature;
  return Status::kOk;
}

float QValue(const Pose& p) { return Hypot(p.x, p.y); }

const char* BranchName(Branch b) {
  switch (b) {
    case Branch::kTrained: return "trained";
    case Branch::kExtend: return "extend";
    case Branch::kCorrect: return "correct";
    case Branch::kAdopt: return "adopt";
  }
  return "?";
}

const char* SpreadName(Spread s) { return options::Spell(options::kSpread, s); }
const char* HeadingSearchName(HeadingSearch s) { return options::Spell(options::kSearch, s); }
const char* MediumRuleName(MediumRule m) { return options::Spell(options::kMedium, m); }

const char* FeatureName(Feature f) {
  switch (f) {
    case Feature::kStatistics: return "statistics";
    case Feature::kMonotone: return "monotone";
    case Feature::kSteps: return "steps";
    case Feature::kAlternate: return "alternate";
    case Feature::kRegion: return "region";
    case Feature::kShown: return "shown";
    case Feature::kWalk: return "walk";
    case Feature::kAdopt: return "adopt";
    case Feature::kTaught: return "taught";
    case Feature::kNearest: return "nearest";
    case Feature::kPeronaMalik: return "perona-malik";
    case Feature::kShare: return "share";
  }
  return "?";
}

namespace actions {

__attribute__((noinline)) float Clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

void ResetEntry(const ActionView& v, std::size_t i, const LearnerConfig& config, Rng& rng) {
  float theta0 = 0.0F;
  if (config.init_heading == InitHeading::kRandom) theta0 = WrapAngle(rng.Uniform(-kPi, kPi));
  v.pose[i] = Pose{0.0F, 0.0F, theta0};
  v.reward[i] = Reward::kUnset;
#if BECKON_WITH_STEPS
  v.step[i] = config.step_len;
#endif
#if BECKON_WITH_ALTERNATE
  v.rejections[i] = 0U;
#endif
#if BECKON_WITH_ADOPT
  v.adoption_refused[i] = 0U;
#endif
#if BECKON_WITH_WALK
  v.stamp[i] = 0U;
#endif
#if BECKON_WITH_TAUGHT
  v.tried[i] = 0U;
#endif
#if BECKON_WITH_REGION
  v.region[i] = kWholeWorld;
#endif
}

void CopyEntry(const ActionView& v, std::size_t from, std::size_t to) {
  v.pose[to] = v.pose[from];
  v.reward[to] = v.reward[from];
#if BECKON_WITH_STEPS
  v.step[to] = v.step[from];
#endif
#if BECKON_WITH_ALTERNATE
  v.rejections[to] = v.rejections[from];
#endif
#if BECKON_WITH_ADOPT
  v.adoption_refused[to] = v.adoption_refused[from];
#endif
#if BECKON_WITH_WALK
  v.stamp[to] = v.stamp[from];
#endif
#if BECKON_WITH_TAUGHT
  v.tried[to] = v.tried[from];
#endif
#if BECKON_WITH_REGION
  v.region[to] = v.region[from];
#endif
}

namespace {

// The step of untrained s: the region search's when chosen (from `shown`, the refused end s
// showed last, when given), else the paper's with the units that enter it.
Decision Step(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count, const LearnerConfig& config,
              Rng& rng, const Pose* shown) {
#if BECKON_WITH_REGION
  if (region::On(config)) return region::Step(v, s, shown != nullptr ? *shown : v.pose[s], config);
#endif
  (void)shown;
  return paper::Step(v, s, members, count, config, rng);
}

}  // namespace

Decision Propose(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count,
                 const ClusterHint& hint, const LearnerConfig& config, Rng& rng) {
  Decision d;
  d.node = s;
  d.source = s;
  const Pose& own = v.pose[s];
  if (v.reward[s] == Reward::kDone) {  // trained: frozen (Algorithm 2 lines 7-8)
    d.branch = Branch::kTrained;
    d.action = own;
    d.base = own;
    return d;
  }
#if BECKON_WITH_SHOWN
  const Pose* shown = shown::Base(v, s, config);  // the refused end the person saw last, if s's
#else
  const Pose* shown = nullptr;
#endif
#if BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT
  const NodeIndex adopt = hint.adopt;
  if (adopt != kNoNode && adopt != s && v.reward[adopt] == Reward::kDone && WantsAdoption(v, s, config)) {
    d.branch = Branch::kAdopt;  // what the cluster learned, tried as it is
    d.source = adopt;
    d.action = v.pose[adopt];
    d.base = shown != nullptr ? *shown : own;
    return d;
  }
#endif
#if BECKON_WITH_WALK
  const NodeIndex follow = hint.follow;
  if (walk::Follows(v, s, follow, config)) {
    // The cluster's newest walk goes on from its newest node, with that node's state.
    const NodeIndex self[1] = {follow};
    d = Step(v, follow, self, 1, config, rng, shown);
    d.node = s;
    d.source = follow;
    d.follows = true;
    return d;
  }
#endif
  (void)hint;
  return Step(v, s, members, count, config, rng, shown);
}

void Commit(const ActionView& v, const Decision& performed, Reward r, const LearnerConfig& config) {
#if BECKON_WITH_SHOWN
  shown::Remember(v, performed, r);
#endif
  Decision d = performed;
#if BECKON_WITH_WALK
  if (d.follows && r == Reward::kBad) d.node = d.source;  // the walk's rejection: the followed node searches on
  if (d.branch != Branch::kTrained) walk::Stamp(v, d.node, r, config);
#endif
  const NodeIndex s = d.node;
#if BECKON_WITH_TAUGHT
  if (r == Reward::kDone) v.tried[s] = 0U;
#endif
  if (d.branch == Branch::kTrained) {
    // A "bad" (the goal teacher's miss) retrains; a "good" agrees with the trained action.
    if (config.retrain_on_miss && r == Reward::kBad) {
#if BECKON_WITH_REGION
      if (region::On(config)) region::Forget(v, s);  // the goal moved, or was never where it was done
#endif
      v.reward[s] = Reward::kBad;
      units::CountRejection(v, s, r);
#if BECKON_WITH_TAUGHT
      if (AdoptsTaught(config.spread)) v.tried[s] = static_cast<std::uint16_t>(1U << TaughtCell(d.action, config));
#endif
    }
    return;
  }
#if BECKON_WITH_REGION
  if (region::On(config)) region::Answer(v, s, d.branch == Branch::kAdopt ? s : performed.source, d, r, config);
#endif
#if BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT
  if (d.branch == Branch::kAdopt) {
    spread::Answer(v, d, r, config);
    return;
  }
#endif
  units::CountRejection(v, s, r);
  units::RecordStep(v, s, d.step);
  paper::Record(v, d, r, config);
}

}  // namespace actions
}  // namespace beckon
