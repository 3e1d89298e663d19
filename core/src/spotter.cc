#include "beckon/spotter.h"

#include <cmath>

#include "beckon/options.h"

namespace beckon {

namespace {
// lo < v <= hi (lo <= v <= hi with `closed`); false for NaN. One call per field keeps the
// check small on a Cortex-M (flash is the budget there).
bool InRange(float v, float lo, float hi, bool closed = false) { return (closed ? v >= lo : v > lo) && v <= hi; }
bool InFrames(std::size_t v, std::size_t lo, std::size_t hi) { return v >= lo && v <= hi; }
}  // namespace

Status SpotterConfig::Validate() const {
  using namespace options;  // the values and the bounds the CLI shares (beckon/options.h)
  constexpr auto kSmoothLo = static_cast<std::size_t>(kSmoothBounds.lo);
  constexpr auto kSegmentLo = static_cast<std::size_t>(kSegmentFramesBounds.lo);
  const bool ok = InRange(open_ratio, 0.0F, 10.0F) && InRange(close_ratio, 0.0F, open_ratio) &&
                  InRange(max_abs_coordinate_m, 0.0F, 1e6F) && InRange(min_torso_m, 0.0F, 10.0F) &&
                  InFrames(smooth_frames, kSmoothLo, kSpotMaxSmooth) && InFrames(max_frames, 0U, kWindowFrames) &&
                  InFrames(min_frames, kSegmentLo, max_frames) &&
                  static_cast<unsigned>(centre) <= static_cast<unsigned>(kLastOf<kCentre>);
#if BECKON_WITH_FOLLOW
  const bool follow = static_cast<unsigned>(mode) <= static_cast<unsigned>(kLastOf<kSpotter>) &&
                      InRange(rise_min, 0.0F, 10.0F) &&
                      InRange(rise_share, 0.0F, 1.0F, true) && InRange(end_share, 0.0F, 1.0F) &&
                      InRange(stop_share, 0.0F, 1.0F, true) && InRange(still_speed, 0.0F, 100.0F) &&
                      InRange(range_start, 0.0F, 10.0F) && InFrames(still_frames, 1U, kWindowFrames) &&
                      InFrames(hold_frames, 1U, kWindowFrames) && lead_frames <= kWindowFrames && reserved == 0U &&
                      InRange(split_share, 0.0F, 1.0F, true) && settle_frames <= kWindowFrames && reserved2 == 0U;
#else
  const bool follow = mode == SpotMode::kExtension;  // kFollow is not compiled in; its fields are unread
#endif
  return ok && follow ? Status::kOk : Status::kInvalidConfig;
}

Status Spotter::Init(const SpotterConfig& config) {
  BECKON_TRY(config.Validate());
  config_ = config;
  configured_ = true;
  Reset();
  return Status::kOk;
}

void Spotter::Reset() {
  frames_ = first_ = peak_frame_ = overflowed_ = 0;
  peak_ = mean_ = 0.0F;
  torso_count_ = torso_head_ = extension_count_ = extension_head_ = pending_head_ = pending_count_ = 0;
  open_ = false;
#if BECKON_WITH_FOLLOW
  for (Hand& h : hands_) h = Hand{};
  valley_ = base_ = low_ = 0.0F;
  low_frame_ = 0;
  range_ = config().range_start;
  still_ = settling_ = 0;
  have_valley_ = false;
#endif
}

namespace {
Status CheckJoint(const Vec3& p, float bound) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p[i])) return Status::kNonFiniteInput;
  }
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(p[i]) > bound) return Status::kInputOutOfRange;
  }
  if (p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F) return Status::kUntrackedFrame;
  return Status::kOk;
}
}  // namespace

Status Spotter::Check(const SpotterFrame& frame) const {
  const SpotterConfig& c = config();
  const float bound = c.max_abs_coordinate_m;
#if BECKON_WITH_FOLLOW
  if (c.mode == SpotMode::kFollow) {
    // Either hand may be untracked, not both; a tracked one must be plausible.
    const Status right = CheckJoint(frame.hand_right, bound);
    const Status left = CheckJoint(frame.hand_left, bound);
    if (right != Status::kOk && right != Status::kUntrackedFrame) return right;
    if (left != Status::kOk && left != Status::kUntrackedFrame) return left;
    if (right != Status::kOk && left != Status::kOk) return Status::kUntrackedFrame;
  } else
#endif
  {
    BECKON_TRY(CheckJoint(frame.hand, bound));
  }
  BECKON_TRY(CheckJoint(frame.hip_centre, bound));
  BECKON_TRY(CheckJoint(frame.shoulder_centre, bound));
  if (!((frame.shoulder_centre - frame.hip_centre).norm() >= c.min_torso_m)) return Status::kInputOutOfRange;
  return Status::kOk;
}

// Keeps the last kSpotTorsoFrames torso lengths both in arrival order (to know which leaves)
// and sorted (the median is the middle one). One removal and one insertion: O(history).
float Spotter::TorsoMedian(float torso) {
  std::size_t n = torso_count_;
  if (n == kSpotTorsoFrames) {
    const float leaving = torso_ring_[torso_head_];
    std::size_t i = 0;
    while (i + 1U < n && torso_sorted_[i] != leaving) ++i;
    for (; i + 1U < n; ++i) torso_sorted_[i] = torso_sorted_[i + 1U];
    --n;
  }
  std::size_t i = n;
  while (i > 0U && torso_sorted_[i - 1U] > torso) {
    torso_sorted_[i] = torso_sorted_[i - 1U];
    --i;
  }
  torso_sorted_[i] = torso;
  torso_ring_[torso_head_] = torso;
  torso_head_ = static_cast<std::uint16_t>((torso_head_ + 1U) % kSpotTorsoFrames);
  torso_count_ = static_cast<std::uint16_t>(n + 1U);
  return torso_sorted_[torso_count_ / 2U];
}

// Queues the open segment ending at `last` (closed at frame `now`) unless it is too short.
void Spotter::Close(std::uint32_t last, std::uint32_t now) {
  open_ = false;
  const SpotterConfig& c = config();
  const std::uint32_t length = last - first_ + 1U;
  if (length < c.min_frames) return;
  Spot s;
  s.first = first_;
  s.last = last;
  s.centre = c.centre == SpotCentre::kPeak ? peak_frame_ : first_ + (last - first_) / 2U;
  s.peak = peak_;
  // Due when the window centred there has arrived; never before the first full window
  // (shifted inward, as a tag window is at the start of a track).
  constexpr std::uint32_t kAfter = static_cast<std::uint32_t>(kWindowFrames - kWindowFrames / 2U - 1U);
  s.due = s.centre + kAfter;
  if (s.due < kWindowFrames - 1U) s.due = static_cast<std::uint32_t>(kWindowFrames - 1U);
  // A peak early in a long segment: the window can no longer be centred on it; the one that
  // ends now is the latest that still holds the peak (now - centre < max_frames + smoothing).
  if (s.due < now) s.due = now;
  if (pending_count_ == kSpotMaxPending) {  // cannot happen with a valid config; keep the newest
    pending_head_ = static_cast<std::uint16_t>((pending_head_ + 1U) % kSpotMaxPending);
    --pending_count_;
    ++overflowed_;
  }
  pending_[(pending_head_ + pending_count_) % kSpotMaxPending] = s;
  ++pending_count_;
}

#if BECKON_WITH_FOLLOW
// kFollow's constants: how fast the rest extension follows (per frame, towards the current
// one): down at once-ish, up quickly while the hand is still outside a segment (a hand held
// out becomes the new rest pose), otherwise slowly (about ten seconds); the smoothing of
// positions and velocities; and the person's range, adapted at every segment's end.
namespace {
constexpr float kRestDown = 0.3F;
constexpr float kRestStill = 0.05F;
constexpr float kRestDrift = 1.0F / 300.0F;
constexpr float kPositionSmooth = 0.2F;
constexpr float kVelocitySmooth = 0.3F;
constexpr float kRangeAdapt = 0.2F;
constexpr float kRangeMin = 0.2F;
constexpr float kRangeMax = 1.5F;
constexpr std::uint32_t kFollowWarmup = 9;  // frames before segments may open
float Norm3(const float* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
}  // namespace

// One kFollow frame (already counted: frames_ is now + 1). Returns true with *due set when a
// segment ended with this frame.
bool Spotter::FollowFrame(const SpotterFrame& frame, float torso, Spot* due) {
  const SpotterConfig& c = config();
  const std::uint32_t now = frames_ - 1U;
  float activation = -1e30F;
  float speed = 0.0F;
  bool any = false;
  const Vec3* joints[2] = {&frame.hand_right, &frame.hand_left};
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec3& p = *joints[i];
    if (p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F) continue;  // untracked: this hand waits
    Hand& h = hands_[i];
    float q[3];
    for (int a = 0; a < 3; ++a) q[a] = (p[a] - frame.hip_centre[a]) / torso;
    if (!h.seen) {
      for (int a = 0; a < 3; ++a) h.position[a] = q[a];
      h.rest = Norm3(q);
      h.seen = true;
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      const float step = kPositionSmooth * (q[a] - h.position[a]);
      h.position[a] += step;
      h.velocity[a] += kVelocitySmooth * (step * kFrameRateHz - h.velocity[a]);
    }
    const float e = Norm3(h.position);
    const float v = Norm3(h.velocity);
    const float rate = e < h.rest ? kRestDown : (!open_ && v < c.still_speed) ? kRestStill : kRestDrift;
    h.rest += rate * (e - h.rest);
    if (e - h.rest > activation) activation = e - h.rest;
    if (v > speed) speed = v;
    any = true;
  }
  if (!any || now < kFollowWarmup) return false;
  mean_ = activation;
  if (!open_) {
    if (!have_valley_ || activation < valley_) valley_ = activation;
    have_valley_ = true;
    const float share = c.rise_share * range_;
    if (activation > valley_ + (share > c.rise_min ? share : c.rise_min)) {
      open_ = true;
      first_ = peak_frame_ = low_frame_ = now;
      peak_ = low_ = activation;
      base_ = valley_;
      still_ = settling_ = 0;
    }
    return false;
  }
  if (activation > peak_) {
    peak_ = low_ = activation;
    peak_frame_ = low_frame_ = now;
  } else if (activation < low_) {
    low_ = activation;
    low_frame_ = now;
  }
  const float rise = peak_ - base_;
  const float fell = rise > 0.0F ? (peak_ - activation) / rise : 0.0F;
  still_ = speed < c.still_speed ? static_cast<std::uint16_t>(still_ + (still_ < 0xFFFFU ? 1U : 0U)) : 0U;
  const bool fallen = fell >= c.end_share || (still_ >= c.still_frames && fell > c.stop_share);
  bool ended = fallen || still_ >= c.hold_frames || now - first_ + 1U >= c.max_frames;
  if (settling_ > 0U) {  // it fell back settle_frames ago or less: due when the wait is over
    ended = --settling_ == 0U || now - first_ + 1U >= c.max_frames;
    if (!ended) return false;
  } else if (fallen && c.settle_frames > 0U && now - first_ + 1U < c.max_frames) {
    settling_ = c.settle_frames;
    return false;
  }
  // A repetition wound straight into the next: the valley between them was deep enough and
  // the activation rose out of it again (only once the segment is long enough to be one).
  const float dip = c.split_share * rise;
  const bool split = !ended && c.split_share > 0.0F && rise > 0.0F && peak_ - low_ >= dip && activation - low_ >= dip &&
                     now - first_ + 1U >= c.min_frames;
  if (!ended && !split) return false;
  open_ = false;
  valley_ = activation;
  if (now - first_ + 1U < c.min_frames) return false;
  range_ += kRangeAdapt * (rise - range_);
  if (range_ < kRangeMin) range_ = kRangeMin;
  if (range_ > kRangeMax) range_ = kRangeMax;
  Spot s;
  s.first = first_ > c.lead_frames ? first_ - c.lead_frames : 0U;
  s.last = split ? low_frame_ : now;
  s.centre = peak_frame_;
  s.due = now;
  s.peak = peak_;
  *due = s;
  if (split) {  // the next repetition started at the valley and is under way
    open_ = true;
    first_ = low_frame_;
    base_ = low_;
    peak_ = low_ = activation;
    peak_frame_ = low_frame_ = now;
    still_ = 0;
  }
  return true;
}

#endif  // BECKON_WITH_FOLLOW

Status Spotter::Push(const SpotterFrame& frame, Spot* due, bool* is_due) {
  BECKON_TRY(Check(frame));
  const SpotterConfig& c = config();
  const std::uint32_t now = frames_;
  ++frames_;
  const float torso = TorsoMedian((frame.shoulder_centre - frame.hip_centre).norm());
#if BECKON_WITH_FOLLOW
  if (c.mode == SpotMode::kFollow) {
    *is_due = FollowFrame(frame, torso, due);
    return Status::kOk;
  }
#endif
  extension_[extension_head_] = (frame.hand - frame.hip_centre).norm() / torso;
  extension_head_ = static_cast<std::uint16_t>((extension_head_ + 1U) % c.smooth_frames);
  if (extension_count_ < c.smooth_frames) ++extension_count_;

  if (extension_count_ == c.smooth_frames) {
    float sum = 0.0F;  // summed afresh each frame: no drift, same order on every platform
    for (std::size_t i = 0; i < c.smooth_frames; ++i) sum += extension_[i];
    mean_ = sum / static_cast<float>(c.smooth_frames);
    // The mean covers the last smooth_frames frames: it describes their middle one.
    const std::uint32_t at = now - (c.smooth_frames - 1U) / 2U;
    if (!open_ && mean_ > c.open_ratio) {
      open_ = true;
      first_ = peak_frame_ = at;
      peak_ = mean_;
    } else if (open_) {
      if (mean_ > peak_) {
        peak_ = mean_;
        peak_frame_ = at;
      }
      if (mean_ < c.close_ratio) {
        Close(at - 1U, now);
      } else if (at - first_ + 1U >= c.max_frames) {
        Close(at, now);  // split: the movement goes on as a new segment from the next frame
        open_ = true;
        first_ = peak_frame_ = at + 1U;
        peak_ = 0.0F;
      }
    }
  }

  *is_due = false;
  if (pending_count_ > 0U && pending_[pending_head_].due <= now) {
    *due = pending_[pending_head_];
    pending_head_ = static_cast<std::uint16_t>((pending_head_ + 1U) % kSpotMaxPending);
    --pending_count_;
    *is_due = true;
  }
  return Status::kOk;
}

Status RejectionThreshold(float* d_sq, std::size_t count, float quantile, float scale, float* out) {
  if (count == 0U || !(quantile > 0.0F && quantile <= 1.0F) || !(scale > 0.0F && scale <= 100.0F)) {
    return Status::kInvalidConfig;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(d_sq[i]) || d_sq[i] < 0.0F) return Status::kNonFiniteInput;
  }
  for (std::size_t i = 1; i < count; ++i) {  // insertion sort: small counts, no heap
    const float v = d_sq[i];
    std::size_t j = i;
    while (j > 0U && d_sq[j - 1U] > v) {
      d_sq[j] = d_sq[j - 1U];
      --j;
    }
    d_sq[j] = v;
  }
  // Nearest rank: ceil(q * count) values at or below. Single precision only (the M4F has no
  // double unit; soft doubles would cost 2 KiB of flash).
  const float r = quantile * static_cast<float>(count);
  auto rank = static_cast<std::size_t>(r);
  if (static_cast<float>(rank) < r) ++rank;
  if (rank < 1U) rank = 1U;
  if (rank > count) rank = count;
  *out = std::sqrt(d_sq[rank - 1U]) * scale;
  return Status::kOk;
}

}  // namespace beckon
