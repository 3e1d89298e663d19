// The region search (beyond the paper; HeadingSearch::kRegion): no heading at all. Every entry
// keeps the box of the world its goal can still lie in (its per-entry state, ActionTable's
// region); a +1 or -1 says on which side of the bisector of base and action the goal lies, so
// the box is cut to that side, and the next action halves the box along its longer side (a
// cutting-plane search: about two answers per halving of the box's area instead of a walk).
// It needs a world (world_half_extent > 0) and uses neither the neighbourhood nor delta_max
// nor the step factors (LearnerConfig::Validate refuses a config that sets them).
#include <cmath>

#include "beckon/actions.h"
#include "units.h"

#if BECKON_WITH_REGION
namespace beckon {
namespace actions {
namespace region {
namespace {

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

// The next action from base: a settled box's centre, else the base mirrored across a line that
// halves the box's longer side (so the bisector of base and action is that line), the other
// coordinate kept inside the box. A base too far outside the box to be mirrored into it goes to
// the box's centre. A base at the middle moves by step_len (at most half the box, at least 2
// step_min). The heading stays the base's.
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

}  // namespace

Decision Step(const ActionView& v, NodeIndex s, const Pose& base, const LearnerConfig& config) {
  Decision d;
  d.node = s;
  d.source = s;
  d.branch = v.reward[s] == Reward::kBad ? Branch::kCorrect : Branch::kExtend;
  d.base = base;
  d.action = RegionAction(v.region[s], d.base, config);
  d.step = config.step_len;  // recorded for the image; the region search has no step
  return d;
}

// The cut box, or, when the box was settled and its centre not done, region_widen x
// region_settle around that centre.
void Answer(const ActionView& v, NodeIndex s, NodeIndex from, const Decision& d, Reward r, const LearnerConfig& config) {
  if (r != Reward::kGood && r != Reward::kBad) return;
  const Box b = ToBox(v.region[from], config);
  if (d.branch != Branch::kAdopt && LongerSide(b) <= config.region_settle) {
    const float half = 0.5F * config.region_widen * config.region_settle;
    v.region[s] = ToRegion(Box{{d.action.x - half, d.action.y - half}, {d.action.x + half, d.action.y + half}}, config);
    return;
  }
  v.region[s] = Cut(b, d.base, d.action, r == Reward::kGood, config);
}

}  // namespace region
}  // namespace actions
}  // namespace beckon
#endif  // BECKON_WITH_REGION
