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
  return Status::kOk;
}

float QValue(const Pose& p) { return Hypot(p.x, p.y); }

namespace actions {

void ResetEntry(const ActionView& v, std::size_t i, const LearnerConfig& config, Rng& rng) {
  float theta0 = 0.0F;
  if (config.init_heading == InitHeading::kRandom) theta0 = WrapAngle(rng.Uniform(-kPi, kPi));
  v.pose[i] = Pose{0.0F, 0.0F, theta0};
  v.reward[i] = Reward::kUnset;
}

Decision Propose(const ActionView& v, NodeIndex s, const NodeIndex* members, std::size_t count,
                 const LearnerConfig& config, Rng& rng) {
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
    d.base = b;
  } else {  // negative branch: undo the rejected step, retake it at a corrected angle
    d.branch = Branch::kCorrect;
    SinCos(own.theta, &sine, &cosine);
    base_x = own.x - config.step_len * cosine;
    base_y = own.y - config.step_len * sine;
    const float delta = rng.Uniform(-config.delta_max_rad, config.delta_max_rad);
    heading = WrapAngle(own.theta + delta);
    d.base = Pose{base_x, base_y, own.theta};
  }
  SinCos(heading, &sine, &cosine);
  d.action = Pose{base_x + config.step_len * cosine, base_y + config.step_len * sine, heading};
  return d;
}

void Commit(const ActionView& v, const Decision& d, Reward r, const LearnerConfig& config) {
  if (d.branch == Branch::kTrained) {
    if (config.retrain_on_miss && r != Reward::kDone) v.reward[d.node] = Reward::kBad;
    return;
  }
  v.pose[d.node] = d.action;
  v.reward[d.node] = r;
}

}  // namespace actions
}  // namespace beckon
