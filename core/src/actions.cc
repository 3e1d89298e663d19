#include "beckon/actions.h"

#include <cmath>

#include "beckon/math.h"

namespace beckon {

Status LearnerConfig::Validate() const {
  if (!(step_len > 0.0F && step_len <= 10.0F)) return Status::kInvalidConfig;
  if (!(delta_max_rad >= 0.0F && delta_max_rad <= kPi)) return Status::kInvalidConfig;
  if (radius != Radius::kSmall && radius != Radius::kMedium && radius != Radius::kLarge) return Status::kInvalidConfig;
  if (init_heading != InitHeading::kZero && init_heading != InitHeading::kRandom) return Status::kInvalidConfig;
  for (std::uint8_t k : knn_k) {
    if (k < 1U || k > kMaxK) return Status::kInvalidConfig;
  }
  if (rule != UpdateRule::kPaper && rule != UpdateRule::kMonotone) return Status::kInvalidConfig;
  if (spread != Spread::kNone && spread != Spread::kNeighbours && spread != Spread::kComponent &&
      spread != Spread::kTaught) {
    return Status::kInvalidConfig;
  }
  if (search != HeadingSearch::kRandom && search != HeadingSearch::kAlternate && search != HeadingSearch::kRegion) {
    return Status::kInvalidConfig;
  }
  if (medium != MediumRule::kLinkedMean && medium != MediumRule::kEdgeMean && medium != MediumRule::kAllWithin) {
    return Status::kInvalidConfig;
  }
  if (!(step_growth >= 1.0F && step_growth <= 4.0F)) return Status::kInvalidConfig;
  if (!(step_shrink >= 0.05F && step_shrink <= 1.0F)) return Status::kInvalidConfig;
  if (!(step_min > 0.0F && step_min <= step_len && step_len <= step_max && step_max <= 10.0F)) {
    return Status::kInvalidConfig;
  }
  if (!(world_half_extent >= 0.0F && world_half_extent <= 1000.0F)) return Status::kInvalidConfig;
  if (!(region_settle >= 0.01F && region_settle <= 10.0F)) return Status::kInvalidConfig;
  if (!(region_widen >= 1.0F && region_widen <= 64.0F)) return Status::kInvalidConfig;
  if (search == HeadingSearch::kRegion && !(world_half_extent > 0.0F)) return Status::kInvalidConfig;  // a box needs a world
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

const char* SpreadName(Spread s) {
  switch (s) {
    case Spread::kNone: return "none";
    case Spread::kNeighbours: return "neighbours";
    case Spread::kComponent: return "component";
    case Spread::kTaught: return "taught";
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

float Clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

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

// A Region in turtlesim units.
struct Box {
  float x_lo, x_hi, y_lo, y_hi;
};

float Unit(const LearnerConfig& config) { return config.world_half_extent / static_cast<float>(kRegionUnits); }

Box ToBox(const Region& r, const LearnerConfig& config) {
  const float u = Unit(config);
  return {static_cast<float>(r.x_lo) * u, static_cast<float>(r.x_hi) * u, static_cast<float>(r.y_lo) * u,
          static_cast<float>(r.y_hi) * u};
}

// Rounded outwards (lo down, hi up) and clamped to the world, so the stored box holds the box.
std::int16_t UnitsDown(float v, const LearnerConfig& config) {
  const float q = std::floor(v / Unit(config));
  return static_cast<std::int16_t>(Clamp(q, -static_cast<float>(kRegionUnits), static_cast<float>(kRegionUnits)));
}
std::int16_t UnitsUp(float v, const LearnerConfig& config) {
  const float q = std::ceil(v / Unit(config));
  return static_cast<std::int16_t>(Clamp(q, -static_cast<float>(kRegionUnits), static_cast<float>(kRegionUnits)));
}

Region ToRegion(const Box& b, const LearnerConfig& config) {
  return {UnitsDown(b.x_lo, config), UnitsUp(b.x_hi, config), UnitsDown(b.y_lo, config), UnitsUp(b.y_hi, config)};
}

float LongerSide(const Box& b) {
  const float wx = b.x_hi - b.x_lo;
  const float wy = b.y_hi - b.y_lo;
  return wx >= wy ? wx : wy;
}

bool Settled(const Region& r, const LearnerConfig& config) { return LongerSide(ToBox(r, config)) <= config.region_settle; }

// The box cut to the side of the bisector of base and action that the answer names: +1, the
// goal is closer to the action; -1, it is not. Clipped as a polygon (the box's four corners
// against one line: at most five), then bounded again. An empty cut (answers that contradict
// each other: a person erred) gives the whole world back.
Region Cut(const Region& region, const Pose& base, const Pose& action, bool good, const LearnerConfig& config) {
  const Box b = ToBox(region, config);
  float nx = action.x - base.x;
  float ny = action.y - base.y;
  float k = 0.5F * ((action.x * action.x + action.y * action.y) - (base.x * base.x + base.y * base.y));
  if (!good) {
    nx = -nx;
    ny = -ny;
    k = -k;
  }
  const float cx[4] = {b.x_lo, b.x_hi, b.x_hi, b.x_lo};
  const float cy[4] = {b.y_lo, b.y_lo, b.y_hi, b.y_hi};
  bool any = false;
  Box out{0.0F, 0.0F, 0.0F, 0.0F};
  auto keep = [&](float x, float y) {
    if (!any) {
      out = Box{x, x, y, y};
      any = true;
      return;
    }
    out.x_lo = x < out.x_lo ? x : out.x_lo;
    out.x_hi = x > out.x_hi ? x : out.x_hi;
    out.y_lo = y < out.y_lo ? y : out.y_lo;
    out.y_hi = y > out.y_hi ? y : out.y_hi;
  };
  for (unsigned i = 0; i < 4U; ++i) {
    const unsigned j = (i + 1U) & 3U;
    const float fi = nx * cx[i] + ny * cy[i] - k;  // >= 0: on the named side
    const float fj = nx * cx[j] + ny * cy[j] - k;
    if (fi >= 0.0F) keep(cx[i], cy[i]);
    if ((fi >= 0.0F) != (fj >= 0.0F)) {
      const float t = fi / (fi - fj);
      keep(cx[i] + t * (cx[j] - cx[i]), cy[i] + t * (cy[j] - cy[i]));
    }
  }
  if (!any) return kWholeWorld;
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
  const float centre_x = 0.5F * (b.x_lo + b.x_hi);
  const float centre_y = 0.5F * (b.y_lo + b.y_hi);
  float x = centre_x;
  float y = centre_y;
  if (LongerSide(b) > config.region_settle) {
    const bool along_x = b.x_hi - b.x_lo >= b.y_hi - b.y_lo;
    const float lo = along_x ? b.x_lo : b.y_lo;
    const float hi = along_x ? b.x_hi : b.y_hi;
    const float from = along_x ? base.x : base.y;
    const float reach_lo = 0.5F * (lo + from) > lo ? 0.5F * (lo + from) : lo;  // the cut keeps the action inside
    const float reach_hi = 0.5F * (hi + from) < hi ? 0.5F * (hi + from) : hi;
    if (reach_lo <= reach_hi) {
      // A base in the middle cannot be mirrored across it: the cut moves half a step off it
      // (a visible first move, an almost even split of a large box), less in a small box.
      float least = 0.5F * config.step_len;
      if (least > 0.25F * (hi - lo)) least = 0.25F * (hi - lo);
      if (least < config.step_min) least = config.step_min;
      float cut = Clamp(0.5F * (lo + hi), reach_lo, reach_hi);
      if (std::fabs(cut - from) < least) cut = hi - from > from - lo ? from + least : from - least;
      const float to = 2.0F * cut - from;
      if (along_x) {
        x = to;
        y = Clamp(base.y, b.y_lo, b.y_hi);
      } else {
        y = to;
        x = Clamp(base.x, b.x_lo, b.x_hi);
      }
    }
  }
  const float h = config.world_half_extent;
  x = Clamp(x, -h, h);
  y = Clamp(y, -h, h);
  return Pose{x, y, base.theta};  // the heading is not searched: a teacher judges where the robot ends
}

// After the answer r to a kRegion decision from `region`: the cut box, or, when the box was
// settled and its centre not done, region_widen x region_settle around that centre.
Region Answered(const Region& region, const Decision& d, Reward r, const LearnerConfig& config) {
  if (d.branch != Branch::kAdopt && Settled(region, config)) {
    const float half = 0.5F * config.region_widen * config.region_settle;
    return ToRegion(Box{d.action.x - half, d.action.x + half, d.action.y - half, d.action.y + half}, config);
  }
  return Cut(region, d.base, d.action, r == Reward::kGood, config);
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
  if (config.spread == Spread::kTaught) return v.reward[s] != Reward::kDone;  // the hint skips what s tried
  return config.spread != Spread::kNone && (v.search[s] & kAdoptionRefused) == 0U &&
         (v.reward[s] == Reward::kUnset || v.reward[s] == Reward::kGood);
}

namespace {

// The step rule for entry s over members[0..count): the positive branch (eq. 3) or the
// negative one. s is not trained.
Decision Step(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count, const LearnerConfig& config,
              Rng& rng) {
  Decision d;
  d.node = s;
  d.source = s;
  const Pose& own = v.pose[s];
  if (config.search == HeadingSearch::kRegion) {  // the box decides, not the neighbours
    d.branch = v.reward[s] == Reward::kBad ? Branch::kCorrect : Branch::kExtend;
    d.base = own;
    d.action = RegionAction(v.region[s], own, config);
    d.step = Clamp(Hypot(d.action.x - own.x, d.action.y - own.y), config.step_min, config.step_max);  // as recorded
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
  const NodeIndex adopt = hint.adopt;
  if (adopt != kNoNode && adopt != s && v.reward[adopt] == Reward::kDone && WantsAdoption(v, s, config)) {
    d.branch = Branch::kAdopt;  // what the cluster learned, tried as it is
    d.source = adopt;
    d.action = v.pose[adopt];
    d.base = own;
    return d;
  }
  const NodeIndex follow = hint.follow;
  if (config.spread != Spread::kNone && follow != kNoNode && follow != s && v.reward[follow] != Reward::kDone &&
      v.reward[follow] != Reward::kUnset && v.stamp[follow] != 0U && v.stamp[follow] > v.stamp[s]) {
    // The cluster's newest walk goes on from its newest node, with that node's state.
    const NodeIndex self[1] = {follow};
    d = Step(v, follow, self, 1, config, rng);
    d.node = s;
    d.source = follow;
    d.follows = true;
    return d;
  }
  return Step(v, s, members, count, config, rng);
}

void Commit(const ActionView& v, const Decision& performed, Reward r, const LearnerConfig& config) {
  Decision d = performed;
  if (d.follows && r == Reward::kBad) d.node = d.source;  // the walk's rejection: the followed node searches on
  if (r != Reward::kBad && d.branch != Branch::kTrained) v.stamp[d.node] = ++*v.clock;
  const NodeIndex s = d.node;
  std::uint8_t rejections = v.search[s] & kRejectionMask;
  const std::uint8_t refused = v.search[s] & kAdoptionRefused;
  if (r == Reward::kBad) {
    rejections = rejections < kRejectionMask ? static_cast<std::uint8_t>(rejections + 1U) : rejections;
  } else {
    rejections = 0U;
  }
  const bool taught = config.spread == Spread::kTaught;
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
  if (region && answered && d.branch == Branch::kAdopt) v.region[s] = Answered(v.region[s], d, r, config);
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
  if (region && answered) v.region[s] = Answered(v.region[performed.source], d, r, config);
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
