#include "beckon/actions.h"

#include <cmath>

#include "beckon/math.h"

namespace beckon {

namespace {
// v in [lo, hi] (false for NaN). Out of line: Validate's many ranges share one copy.
__attribute__((noinline)) bool Within(float v, float lo, float hi) { return v >= lo && v <= hi; }
template <class E>
bool AtMost(E v, E last) {
  return static_cast<unsigned>(v) <= static_cast<unsigned>(last);
}
}  // namespace

Status LearnerConfig::Validate() const {
  bool ok = step_len > 0.0F && Within(step_len, 0.0F, 10.0F) && Within(delta_max_rad, 0.0F, kPi);
  ok = ok && AtMost(radius, Radius::kLarge) && AtMost(init_heading, InitHeading::kRandom);
  for (std::uint8_t k : knn_k) ok = ok && k >= 1U && k <= kMaxK;
  ok = ok && AtMost(rule, UpdateRule::kMonotone) && AtMost(spread, kLastSpread) &&
       AtMost(search, HeadingSearch::kRegion) && AtMost(medium, MediumRule::kAllWithin);
  ok = ok && Within(step_growth, 1.0F, 4.0F) && Within(step_shrink, 0.05F, 1.0F);
  ok = ok && step_min > 0.0F && step_min <= step_len && Within(step_max, step_len, 10.0F);
  ok = ok && Within(world_half_extent, 0.0F, 1000.0F) && Within(region_settle, 0.01F, 10.0F) &&
       Within(region_widen, 1.0F, 64.0F);
  ok = ok && (search != HeadingSearch::kRegion || world_half_extent > 0.0F);  // a box needs a world
  return ok ? Status::kOk : Status::kInvalidConfig;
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

const char* SpreadName(Spread s) {
  switch (s) {
    case Spread::kNone: return "none";
    case Spread::kNeighbours: return "neighbours";
    case Spread::kComponent: return "component";
    case Spread::kTaught: return "taught";
    case Spread::kNearest: return "nearest";
  }
  return "?";
}

const char* HeadingSearchName(HeadingSearch s) {
  switch (s) {
    case HeadingSearch::kRandom: return "random";
    case HeadingSearch::kAlternate: return "alternate";
    case HeadingSearch::kRegion: return "region";
  }
  return "?";
}

const char* MediumRuleName(MediumRule m) {
  switch (m) {
    case MediumRule::kLinkedMean: return "linked-mean";
    case MediumRule::kEdgeMean: return "edge-mean";
    case MediumRule::kAllWithin: return "all-within";
  }
  return "?";
}

namespace actions {
namespace {

__attribute__((noinline)) float Clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }  // one copy: flash

// The headings one kAlternate sweep tries besides the last accepted one: h + j d for
// j = 1, -1, 2, -2, ... while |j d| <= pi, pi itself once (d = 40 deg: 8, 90 deg: 3), at most
// kMaxSweep. Counted, not divided: the M0+ has no divide instruction.
constexpr unsigned kMaxSweep = 64U;
unsigned SweepLength(const LearnerConfig& config) {
  if (!(config.delta_max_rad > 0.0F)) return 1U;
  unsigned headings = 1U;
  for (float turned = config.delta_max_rad; turned < 2.0F * kPi - 1e-4F && headings <= kMaxSweep; turned += config.delta_max_rad) {
    ++headings;
  }
  return headings > 1U ? headings - 1U : 1U;
}

// Where the r-th rejection in a row (r >= 1) falls in its sweep: 0 for the first of each.
unsigned SweepPosition(unsigned rejections, unsigned sweep) {
  unsigned k = rejections > 0U ? rejections - 1U : 0U;  // rejections <= kRejectionMask
  while (k >= sweep) k -= sweep;
  return k;
}

// The length of s's next step: its last one, grown after a +1 and shrunk after a -1. With
// both factors 1 (the paper) this is step_len exactly, so the default path is unchanged.
// kAlternate shrinks only on the first rejection of a run (an overshoot: the heading was
// good, the step too long) and after each full sweep of headings (every heading was worse:
// the goal is within about half a step), so a heading search keeps its step.
float NextStep(const ActionView& v, NodeIndex s, const LearnerConfig& config) {
  float step = v.step[s];
  if (v.reward[s] == Reward::kGood) step *= config.step_growth;
  if (v.reward[s] == Reward::kBad) {
    const bool sweep_start =
        config.search == HeadingSearch::kRandom || SweepPosition(v.search[s] & kRejectionMask, SweepLength(config)) == 0U;
    if (sweep_start) step *= config.step_shrink;
  }
  return Clamp(step, config.step_min, config.step_max);
}

// The heading correction of the negative branch.
float Correction(const ActionView& v, NodeIndex s, const LearnerConfig& config, Rng& rng) {
  if (config.search == HeadingSearch::kRandom) return rng.Uniform(-config.delta_max_rad, config.delta_max_rad);
  // The k-th rejection in a row turns by (-1)^(k+1) k delta: net +d, -d, +2d, -2d, ... from
  // the last heading that was not rejected, around the circle in one sweep.
  const unsigned k = SweepPosition(v.search[s] & kRejectionMask, SweepLength(config)) + 1U;
  const float turn = static_cast<float>(k) * config.delta_max_rad;
  return (k & 1U) != 0U ? turn : -turn;
}

// --- kRegion: the box the goal can lie in --------------------------------------------------

// A Region in turtlesim units, by axis (0: x, 1: y).
struct Box {
  float lo[2];
  float hi[2];
};

float Unit(const LearnerConfig& config) { return config.world_half_extent / static_cast<float>(kRegionUnits); }

__attribute__((noinline)) Box ToBox(const Region& r, const LearnerConfig& config) {  // one copy: flash
  const float u = Unit(config);
  return {{static_cast<float>(r.x_lo) * u, static_cast<float>(r.y_lo) * u},
          {static_cast<float>(r.x_hi) * u, static_cast<float>(r.y_hi) * u}};
}

// Whole units, rounded outwards (up: towards +inf, else towards -inf) and clamped to the
// world, so the stored box holds the box. Truncation, then one unit more where it cut off a
// fraction: no libm on the target.
std::int16_t Units(float v, bool up, const LearnerConfig& config) {
  const float q = Clamp(v / Unit(config), -static_cast<float>(kRegionUnits), static_cast<float>(kRegionUnits));
  auto n = static_cast<std::int16_t>(q);
  if (up ? static_cast<float>(n) < q : static_cast<float>(n) > q) n = static_cast<std::int16_t>(up ? n + 1 : n - 1);
  return n;
}

Region ToRegion(const Box& b, const LearnerConfig& config) {
  return {Units(b.lo[0], false, config), Units(b.hi[0], true, config), Units(b.lo[1], false, config),
          Units(b.hi[1], true, config)};
}

float LongerSide(const Box& b) {
  const float wx = b.hi[0] - b.lo[0];
  const float wy = b.hi[1] - b.lo[1];
  return wx >= wy ? wx : wy;
}

// The box b cut to the side of the bisector of base and action that the answer names: +1, the
// goal is closer to the action; -1, it is not. Clipped as a polygon (the box's four corners
// against one line: at most five), then bounded again. An empty cut (answers that contradict
// each other: a person erred) gives the whole world back.
Region Cut(const Box& b, const Pose& base, const Pose& action, bool good, const LearnerConfig& config) {
  float nx = action.x - base.x;
  float ny = action.y - base.y;
  float k = 0.5F * ((action.x * action.x + action.y * action.y) - (base.x * base.x + base.y * base.y));
  if (!good) {
    nx = -nx;
    ny = -ny;
    k = -k;
  }
  const float cx[4] = {b.lo[0], b.hi[0], b.hi[0], b.lo[0]};
  const float cy[4] = {b.lo[1], b.lo[1], b.hi[1], b.hi[1]};
  float p[8][2];  // the clipped polygon: kept corners and crossings, at most 5
  unsigned n = 0;
  for (unsigned i = 0; i < 4U; ++i) {
    const unsigned j = (i + 1U) & 3U;
    const float fi = nx * cx[i] + ny * cy[i] - k;  // >= 0: on the named side
    const float fj = nx * cx[j] + ny * cy[j] - k;
    if (fi >= 0.0F) {
      p[n][0] = cx[i];
      p[n++][1] = cy[i];
    }
    if ((fi >= 0.0F) != (fj >= 0.0F)) {
      const float t = fi / (fi - fj);
      p[n][0] = cx[i] + t * (cx[j] - cx[i]);
      p[n++][1] = cy[i] + t * (cy[j] - cy[i]);
    }
  }
  if (n == 0U) return kWholeWorld;
  Box out{{p[0][0], p[0][1]}, {p[0][0], p[0][1]}};
  for (unsigned m = 1; m < n; ++m) {
    for (unsigned a = 0; a < 2U; ++a) {
      out.lo[a] = p[m][a] < out.lo[a] ? p[m][a] : out.lo[a];
      out.hi[a] = p[m][a] > out.hi[a] ? p[m][a] : out.hi[a];
    }
  }
  return ToRegion(out, config);
}

// The next action of a kRegion entry from base (its own pose): a settled box's centre, else
// the base mirrored across a line that halves the box's longer side (so the bisector of base
// and action is that line), the other coordinate kept inside the box. A base too far outside
// the box to be mirrored into it goes to the box's centre. A base at the middle moves by
// step_len (at most half the box, at least 2 step_min).
// The heading stays the base's.
Pose RegionAction(const Region& region, const Pose& base, const LearnerConfig& config) {
  const Box b = ToBox(region, config);
  const float from[2] = {base.x, base.y};
  float to[2] = {0.5F * (b.lo[0] + b.hi[0]), 0.5F * (b.lo[1] + b.hi[1])};  // the centre
  if (LongerSide(b) > config.region_settle) {
    const unsigned a = b.hi[0] - b.lo[0] >= b.hi[1] - b.lo[1] ? 0U : 1U;  // the longer side
    const float lo = b.lo[a];
    const float hi = b.hi[a];
    const float f = from[a];
    const float reach_lo = 0.5F * (lo + f) > lo ? 0.5F * (lo + f) : lo;  // the cut keeps the action inside
    const float reach_hi = 0.5F * (hi + f) < hi ? 0.5F * (hi + f) : hi;
    if (reach_lo <= reach_hi) {
      // A base in the middle cannot be mirrored across it: the cut moves half a step off it
      // (a visible first move, an almost even split of a large box), less in a small box.
      float least = 0.5F * config.step_len;
      if (least > 0.25F * (hi - lo)) least = 0.25F * (hi - lo);
      if (least < config.step_min) least = config.step_min;
      float cut = Clamp(0.5F * (lo + hi), reach_lo, reach_hi);
      if (std::fabs(cut - f) < least) cut = hi - f > f - lo ? f + least : f - least;
      const unsigned o = 1U - a;
      to[a] = 2.0F * cut - f;
      to[o] = Clamp(from[o], b.lo[o], b.hi[o]);
    }
  }
  const float h = config.world_half_extent;
  return Pose{Clamp(to[0], -h, h), Clamp(to[1], -h, h), base.theta};  // a teacher judges where the robot ends
}

// After the answer r to a kRegion decision from `region`: the cut box, or, when the box was
// settled and its centre not done, region_widen x region_settle around that centre.
Region Answered(const Region& region, const Decision& d, Reward r, const LearnerConfig& config) {
  const Box b = ToBox(region, config);
  if (d.branch != Branch::kAdopt && LongerSide(b) <= config.region_settle) {
    const float half = 0.5F * config.region_widen * config.region_settle;
    return ToRegion(Box{{d.action.x - half, d.action.y - half}, {d.action.x + half, d.action.y + half}}, config);
  }
  return Cut(b, d.base, d.action, r == Reward::kGood, config);
}

}  // namespace

unsigned TaughtCell(const Pose& action, const LearnerConfig& config) {
  const float half = config.world_half_extent > 0.0F ? config.world_half_extent : 8.0F;
  const float scale = 2.0F / half;  // cells of half / 2 units: index = (x + half) / (half / 2)
  float fx = Clamp((action.x + half) * scale, 0.0F, 3.0F);
  float fy = Clamp((action.y + half) * scale, 0.0F, 3.0F);
  if (!(fx >= 0.0F)) fx = 0.0F;  // poses are finite; a NaN must still not reach the conversion
  if (!(fy >= 0.0F)) fy = 0.0F;
  return static_cast<unsigned>(fx) + 4U * static_cast<unsigned>(fy);
}

void ResetEntry(const ActionView& v, std::size_t i, const LearnerConfig& config, Rng& rng) {
  float theta0 = 0.0F;
  if (config.init_heading == InitHeading::kRandom) theta0 = WrapAngle(rng.Uniform(-kPi, kPi));
  v.pose[i] = Pose{0.0F, 0.0F, theta0};
  v.reward[i] = Reward::kUnset;
  v.step[i] = config.step_len;
  v.search[i] = 0U;
  v.stamp[i] = 0U;
  v.tried[i] = 0U;
  v.region[i] = kWholeWorld;
}

bool WantsAdoption(const ActionView& v, NodeIndex s, const LearnerConfig& config) {
  if (AdoptsTaught(config.spread)) return v.reward[s] != Reward::kDone;  // the hint skips what s tried
  return config.spread != Spread::kNone && (v.search[s] & kAdoptionRefused) == 0U &&
         (v.reward[s] == Reward::kUnset || v.reward[s] == Reward::kGood);
}

namespace {

// The step rule for entry s over members[0..count): the positive branch (eq. 3) or the
// negative one. s is not trained. kRegion steps from `shown` when it is given (RefusedShown).
Decision Step(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count, const LearnerConfig& config,
              Rng& rng, const Pose* shown) {
  Decision d;
  d.node = s;
  d.source = s;
  const Pose& own = v.pose[s];
  if (config.search == HeadingSearch::kRegion) {  // the box decides, not the neighbours
    d.branch = v.reward[s] == Reward::kBad ? Branch::kCorrect : Branch::kExtend;
    d.base = shown != nullptr ? *shown : own;
    d.action = RegionAction(v.region[s], d.base, config);
    d.step = config.step_len;  // recorded for the image; the region search has no step
    return d;
  }
  // Candidates: positively rewarded members; trained ones (r == 0) are thereby excluded.
  const float q_own = QValue(own);
  NodeIndex best = kNoNode;
  float best_q = 0.0F;
  for (std::size_t m = 0; m < count; ++m) {
    const NodeIndex n = members[m];
    if (v.reward[n] != Reward::kGood) continue;
    const float q = QValue(v.pose[n]);
    if (config.strict_q && q < q_own) continue;
    // Highest Q wins; ties prefer s, then the lowest index.
    const bool better = best == kNoNode || q > best_q ||
                        (q == best_q && best != s && (n == s || n < best));
    if (better) {
      best = n;
      best_q = q;
    }
  }
  if (best == kNoNode && v.reward[s] == Reward::kUnset) best = s;  // first try extends (0, 0, theta0)

  const bool monotone = config.rule == UpdateRule::kMonotone;
  const float step = NextStep(v, s, config);
  float base_x = 0.0F;
  float base_y = 0.0F;
  float heading = 0.0F;
  float sine = 0.0F;
  float cosine = 0.0F;
  if (best != kNoNode) {  // positive branch, eq. (3)
    const Pose& b = v.pose[best];
    d.branch = Branch::kExtend;
    d.source = best;
    base_x = b.x;
    base_y = b.y;
    heading = b.theta;
    d.base = monotone ? own : b;  // monotone: "did the robot do better than this node did?"
  } else if (monotone) {  // negative branch from the node's own (never rejected) pose
    d.branch = Branch::kCorrect;
    base_x = own.x;
    base_y = own.y;
    heading = WrapAngle(own.theta + Correction(v, s, config, rng));
    d.base = own;
  } else {  // negative branch: undo the rejected step, retake it at a corrected angle
    d.branch = Branch::kCorrect;
    SinCos(own.theta, &sine, &cosine);
    base_x = own.x - v.step[s] * cosine;
    base_y = own.y - v.step[s] * sine;
    heading = WrapAngle(own.theta + Correction(v, s, config, rng));
    d.base = Pose{base_x, base_y, own.theta};
  }
  SinCos(heading, &sine, &cosine);
  float x = base_x + step * cosine;
  float y = base_y + step * sine;
  if (config.world_half_extent > 0.0F) {  // the robot stops at the wall: so does the action
    x = Clamp(x, -config.world_half_extent, config.world_half_extent);
    y = Clamp(y, -config.world_half_extent, config.world_half_extent);
  }
  d.action = Pose{x, y, heading};
  d.step = step;
  return d;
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
  // The person compares with the refused end they saw last, if it was s's (RefusedShown).
  const Pose* shown = config.search == HeadingSearch::kRegion && v.refused->set && v.refused->node == s
                          ? &v.refused->action
                          : nullptr;
  const NodeIndex adopt = hint.adopt;
  if (adopt != kNoNode && adopt != s && v.reward[adopt] == Reward::kDone && WantsAdoption(v, s, config)) {
    d.branch = Branch::kAdopt;  // what the cluster learned, tried as it is
    d.source = adopt;
    d.action = v.pose[adopt];
    d.base = shown != nullptr ? *shown : own;
    return d;
  }
  const NodeIndex follow = hint.follow;
  if (config.spread != Spread::kNone && follow != kNoNode && follow != s && v.reward[follow] != Reward::kDone &&
      v.reward[follow] != Reward::kUnset && v.stamp[follow] != 0U && v.stamp[follow] > v.stamp[s]) {
    // The cluster's newest walk goes on from its newest node, with that node's state.
    const NodeIndex self[1] = {follow};
    d = Step(v, follow, self, 1, config, rng, shown);
    d.node = s;
    d.source = follow;
    d.follows = true;
    return d;
  }
  return Step(v, s, members, count, config, rng, shown);
}

void Commit(const ActionView& v, const Decision& performed, Reward r, const LearnerConfig& config) {
  RefusedShown& shown = *v.refused;  // written whole every time: no branch, less flash
  shown.action = performed.action;
  shown.node = performed.node;
  shown.set = performed.branch == Branch::kAdopt && r == Reward::kBad;
  Decision d = performed;
  if (d.follows && r == Reward::kBad) d.node = d.source;  // the walk's rejection: the followed node searches on
  // A stamp marks the walk a cluster follows: an improvement, and under kNearest any answer
  // (a "bad" cuts the region too; the next performance of the gesture goes on from it).
#if BECKON_WITH_STATISTICS
  const bool stamps = r != Reward::kBad || config.spread == Spread::kNearest;
#else
  const bool stamps = r != Reward::kBad;
#endif
  if (stamps && d.branch != Branch::kTrained) v.stamp[d.node] = ++*v.clock;
  const NodeIndex s = d.node;
  std::uint8_t rejections = v.search[s] & kRejectionMask;
  const std::uint8_t refused = v.search[s] & kAdoptionRefused;
  if (r == Reward::kBad) {
    rejections = rejections < kRejectionMask ? static_cast<std::uint8_t>(rejections + 1U) : rejections;
  } else {
    rejections = 0U;
  }
  const bool taught = AdoptsTaught(config.spread);
  const bool region = config.search == HeadingSearch::kRegion;
  const bool answered = r == Reward::kGood || r == Reward::kBad;
  if (r == Reward::kDone) v.tried[s] = 0U;
  if (d.branch == Branch::kTrained) {
    // A "bad" (the goal teacher's miss) retrains; a "good" agrees with the trained action.
    if (config.retrain_on_miss && r == Reward::kBad) {
      if (region) v.region[s] = kWholeWorld;  // the goal moved, or was never where it was done
      v.reward[s] = Reward::kBad;
      v.search[s] = static_cast<std::uint8_t>(refused | rejections);
      if (taught) v.tried[s] = static_cast<std::uint16_t>(1U << TaughtCell(d.action, config));
    }
    return;
  }
  if (region && answered) {  // the box the decision came from, cut
    v.region[s] = Answered(v.region[d.branch == Branch::kAdopt ? s : performed.source], d, r, config);
  }
  if (d.branch == Branch::kAdopt && taught) {
    if (r == Reward::kDone) {
      v.pose[s] = d.action;
      v.reward[s] = r;
      v.search[s] = 0U;
      return;
    }
    // Tried, not done: never offered again; a +1 walks on from the taught action.
    v.tried[s] = static_cast<std::uint16_t>(v.tried[s] | (1U << TaughtCell(d.action, config)));
    if (r == Reward::kGood) {
      v.pose[s] = d.action;
      v.reward[s] = r;
      v.search[s] = 0U;
    }
    return;
  }
  if (d.branch == Branch::kAdopt) {
    if (r == Reward::kBad) {  // not this node's action: keep the pose, never offer it again
      v.search[s] = static_cast<std::uint8_t>(kAdoptionRefused | (v.search[s] & kRejectionMask));
      return;
    }
    v.pose[s] = d.action;  // its step length stays: it walks on from the adopted pose
    v.reward[s] = r;
    v.search[s] = refused;
    return;
  }
  v.search[s] = static_cast<std::uint8_t>(refused | rejections);
  v.step[s] = d.step;
  v.reward[s] = r;
  if (r == Reward::kBad && config.rule == UpdateRule::kMonotone) {
    v.pose[s].theta = d.action.theta;  // the rejected heading only: the pose stays
    return;
  }
  v.pose[s] = d.action;
}

}  // namespace actions
}  // namespace beckon
