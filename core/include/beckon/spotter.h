#pragma once
// Spotting gestures in a continuous stream (algorithm.md §3, spotting), and rejecting the ones the
// model does not know.
//
//   frame (hand, hip centre, shoulder centre)
//     -> extension e = |hand - hip centre| / median |shoulder centre - hip centre|
//     -> mean of the last smooth_frames e
//     -> hysteresis: a segment opens above open_ratio and closes below close_ratio;
//        shorter than min_frames: dropped; longer than max_frames: split
//     -> its centre (peak or midpoint) -> once the kWindowFrames-frame window centred there
//        has arrived (kWindowFrames / 2 - 1 frames later), the spot is due.
//
// Extension, not speed: a "beat both" is four or five beats and a "shoot" holds still, so a
// speed spotter fires on every sub-movement; the hand's distance from the body rises once
// per repetition. Dividing by the torso length makes the thresholds independent of the
// person's size and distance to the sensor.
//
// The spotter counts accepted frames (0, 1, 2, ...); every frame number below is in that
// count. Fed together with an engine through PushLive, the engine's window then holds the
// frames [centre - kWindowFrames / 2, centre + kWindowFrames / 2 - 1] exactly when a spot is
// due, like a training window centred on its tag. Everything is by value and bounded; a frame
// that is refused changes nothing.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/engine.h"
#include "beckon/status.h"
#include "beckon/types.h"

namespace beckon {

inline constexpr std::size_t kSpotMaxSmooth = 32;   ///< longest extension mean, frames
inline constexpr std::size_t kSpotTorsoFrames = 63;  ///< torso lengths the median is taken over
/// Spots waiting for their window. Segments are disjoint and at least min_frames (>= 8) long,
/// and one waits at most kWindowFrames / 2 frames, so at most 75 / 8 + 1 = 10 wait at once.
inline constexpr std::size_t kSpotMaxPending = 12;

/// How segments are found.
enum class SpotMode : std::uint8_t {
  /// Issue 10's spotter: one hand's extension from the hip against fixed thresholds in torso
  /// lengths, the window centred on the movement's peak, due when that window is complete.
  kExtension,
  /// Issue 22's: follows the person. Both hands (whichever moves; one may be untracked), each
  /// relative to its own rest pose, which adapts online; a segment opens when the activation
  /// rises by a share of the person's own range above the last valley, and ends when the hands
  /// stop (after a fall from the peak, or held still at it) or fall back most of the way, so no
  /// return to rest is needed between repetitions. Due at the segment's end: the decision
  /// describes the segment (first - lead_frames .. due).
  kFollow,
};

/// Which frame of a segment the window is centred on.
enum class SpotCentre : std::uint8_t {
  kPeak,      ///< default: the frame of the largest mean extension (a tag marks the action point)
  kMidpoint,  ///< option: halfway between the segment's first and last frame
};

struct SpotterConfig {
  /// A segment opens when the mean extension exceeds this (hand distance from the hip centre
  /// in torso lengths). (0, 10].
  float open_ratio = 1.2F;
  /// An open segment closes when the mean extension falls below this. (0, open_ratio].
  float close_ratio = 1.08F;
  /// Frames with a coordinate beyond +-this many metres are refused. (0, 1e6].
  float max_abs_coordinate_m = 20.0F;
  /// Torso lengths (|shoulder centre - hip centre|) below this many metres are refused: a
  /// tracker that puts both joints on one point cannot scale anything. (0, 10].
  float min_torso_m = 0.05F;
  /// Extensions are averaged over this many frames (Kinect jitter). 1..kSpotMaxSmooth.
  std::uint16_t smooth_frames = 9;
  /// Segments shorter than this many frames are dropped (fidgeting). 8..max_frames.
  std::uint16_t min_frames = 12;
  /// Segments longer than this many frames are split. min_frames..kWindowFrames.
  std::uint16_t max_frames = static_cast<std::uint16_t>(kWindowFrames);
  SpotCentre centre = SpotCentre::kPeak;
  SpotMode mode = SpotMode::kExtension;
#if BECKON_WITH_FOLLOW
  // kFollow only (activations are in torso lengths above the hand's own rest extension).
  /// A segment opens when the activation rises this much above the last valley ... (0, 10]
  float rise_min = 0.15F;
  /// ... or this share of the person's range (the mean prominence of their segments), if more. [0, 1]
  float rise_share = 0.4F;
  /// A segment ends once the activation fell back this share of its rise ... (0, 1]
  float end_share = 0.9F;
  /// ... or the hands were still for still_frames after falling this share ... [0, 1]
  float stop_share = 0.3F;
  /// A hand is still below this speed (torso lengths per second, smoothed). (0, 100]
  float still_speed = 0.3F;
  /// The range a new stream starts with (torso lengths). (0, 10]
  float range_start = 0.6F;
  /// Frames of stillness that end a segment after a fall. 1..kWindowFrames
  std::uint16_t still_frames = 4;
  /// Frames of stillness that end a segment without a fall (held at the peak). 1..kWindowFrames
  std::uint16_t hold_frames = 12;
  /// Frames before the segment's opening that its description includes. 0..kWindowFrames
  std::uint16_t lead_frames = 10;
  std::uint16_t reserved = 0;  ///< explicit padding
  /// Back-to-back repetitions (a movement wound on without a fall): once the activation fell
  /// this share of the segment's rise below its peak and rose as much again, the segment ends
  /// there (due now) and the next one opens at that valley. 0: off (one segment). [0, 1]
  float split_share = 0.0F;
  /// Frames a segment that ended by falling back waits before it is due (a tag at the end of
  /// the return comes a little after the fall; a hold at the peak does not wait). 0..kWindowFrames
  std::uint16_t settle_frames = 0;
  std::uint16_t reserved2 = 0;  ///< explicit padding
#endif  // (without kFollow, mode takes the byte that was padding)

  Status Validate() const;
};
static_assert(sizeof(SpotterConfig) == (BECKON_WITH_FOLLOW ? 64 : 24), "SpotterConfig has no implicit padding");

/// One frame of the stream: the joint the paper's descriptor follows (`hand`), the two the
/// spotter scales by, and what kFollow and the statistics descriptor read (both hands, both
/// shoulders). Metres, sensor space; an all-zero joint is untracked. kExtension reads hand,
/// hip and shoulder centre; kFollow hip and shoulder centre and whichever hands are tracked
/// (at least one).
struct SpotterFrame {
  Vec3 hand = Vec3::Zero();
  Vec3 hip_centre = Vec3::Zero();
  Vec3 shoulder_centre = Vec3::Zero();
#if BECKON_WITH_FOLLOW || BECKON_WITH_STATISTICS  // (the paper's image carries neither)
  Vec3 hand_left = Vec3::Zero();
  Vec3 hand_right = Vec3::Zero();
  Vec3 shoulder_left = Vec3::Zero();
  Vec3 shoulder_right = Vec3::Zero();
#endif
};

/// A spotted movement whose window is complete (kExtension), or that ended (kFollow).
struct Spot {
  /// First frame of the segment (kFollow: of its description, lead_frames before it opened,
  /// never before frame 0); the description is first..due.
  std::uint32_t first = 0;
  std::uint32_t last = 0;    ///< last frame of the segment
  std::uint32_t centre = 0;  ///< the window's centre frame
  /// The frame at which it became due: the last frame of its window. centre + kWindowFrames/2
  /// - 1, or later when that had passed when the segment closed (a peak early in a long
  /// segment), or kWindowFrames - 1 at the stream's start.
  std::uint32_t due = 0;
  float peak = 0.0F;         ///< largest mean extension in the segment
  std::uint32_t reserved = 0;  ///< explicit padding
};
static_assert(sizeof(Spot) == 24, "Spot has no implicit padding");

class Spotter {
 public:
  /// Validates config and empties every history. On error nothing changes.
  Status Init(const SpotterConfig& config);
  /// Empties every history (a new stream), keeping the config.
  void Reset();

  /// kOk if Push would accept the frame; otherwise the reason (nothing changes):
  /// kNonFiniteInput, kInputOutOfRange (a coordinate, or a torso shorter than min_torso_m),
  /// kUntrackedFrame (a joint is all zero).
  Status Check(const SpotterFrame& frame) const;

  /// Appends one frame. On kOk, *due is set if a spot became due with this frame (at most one
  /// per frame; a later one waits for the next frame). Refused frames change nothing and are
  /// not counted. O(kSpotTorsoFrames + smooth_frames).
  Status Push(const SpotterFrame& frame, Spot* due, bool* is_due);

  /// The config Init took; SpotterConfig{} before any Init.
  const SpotterConfig& config() const { return configured_ ? config_ : kDefaultConfig; }
  /// Frames accepted since Init or Reset.
  std::uint32_t frames() const { return frames_; }
  /// The current mean extension (0 until smooth_frames frames arrived).
  float extension() const { return mean_; }
  bool in_segment() const { return open_; }
  std::size_t pending() const { return pending_count_; }
  /// Spots dropped because kSpotMaxPending were waiting (cannot happen with a valid config).
  std::uint32_t overflowed() const { return overflowed_; }

 private:
  float TorsoMedian(float torso);
  void Close(std::uint32_t last, std::uint32_t now);
#if BECKON_WITH_FOLLOW
  bool FollowFrame(const SpotterFrame& frame, float torso, Spot* due);
#endif

  // kFollow: per hand (0 right, 1 left) a smoothed position (relative to the hip centre, torso
  // lengths), a smoothed velocity (torso lengths per second) and the rest extension.
  struct Hand {
    float position[3];
    float velocity[3];
    float rest;
    bool seen;
  };

  // Every member starts all zero, so that a static Spotter lives in .bss rather than carrying a
  // 984-byte initial image in flash (.data); until Init, config() is the default config.
  static constexpr SpotterConfig kDefaultConfig{};
  static constexpr SpotterConfig Zeroed() {
    SpotterConfig c;
    c.open_ratio = c.close_ratio = c.max_abs_coordinate_m = c.min_torso_m = 0.0F;
    c.smooth_frames = c.min_frames = c.max_frames = 0U;
    c.centre = static_cast<SpotCentre>(0);
    c.mode = static_cast<SpotMode>(0);
#if BECKON_WITH_FOLLOW
    c.rise_min = c.rise_share = c.end_share = c.stop_share = c.still_speed = c.range_start = 0.0F;
    c.still_frames = c.hold_frames = c.lead_frames = 0U;
    c.split_share = 0.0F;
    c.settle_frames = 0U;
#endif
    return c;
  }
  SpotterConfig config_ = Zeroed();
  bool configured_ = false;
  float torso_sorted_[kSpotTorsoFrames] = {};  // the last torso lengths, ascending
  float torso_ring_[kSpotTorsoFrames] = {};    // the same, in arrival order
  float extension_[kSpotMaxSmooth] = {};       // the last extensions, ring
  Spot pending_[kSpotMaxPending] = {};         // ring, oldest first
  std::uint32_t frames_ = 0;
  std::uint32_t first_ = 0;  // open segment
  std::uint32_t peak_frame_ = 0;
  std::uint32_t overflowed_ = 0;
  float peak_ = 0.0F;
  float mean_ = 0.0F;
  std::uint16_t torso_count_ = 0;
  std::uint16_t torso_head_ = 0;
  std::uint16_t extension_count_ = 0;
  std::uint16_t extension_head_ = 0;
  std::uint16_t pending_head_ = 0;
  std::uint16_t pending_count_ = 0;
  bool open_ = false;
#if BECKON_WITH_FOLLOW
  Hand hands_[2] = {};
  float valley_ = 0.0F;  // the lowest activation since the last segment
  float base_ = 0.0F;    // the open segment's valley
  float range_ = 0.0F;   // the person's range: mean rise of their segments
  float low_ = 0.0F;     // the open segment's lowest activation since its peak (split_share)
  std::uint32_t low_frame_ = 0;
  std::uint16_t still_ = 0;  // frames the hands have been still in the open segment
  std::uint16_t settling_ = 0;  // frames the open segment, ended by a fall, still waits (settle_frames)
  bool have_valley_ = false;
#endif
};

/// The hand relative to the hip centre in torso lengths (DescriptorFrame::kBody). The frame
/// must pass Spotter::Check (a torso of at least min_torso_m).
inline Vec3 BodyRelative(const SpotterFrame& frame) {
  return (frame.hand - frame.hip_centre) / (frame.shoulder_centre - frame.hip_centre).norm();
}

#if BECKON_WITH_STATISTICS
/// The joints of a SpotterFrame the statistics descriptor reads.
inline BodyFrame ToBodyFrame(const SpotterFrame& f) {
  BodyFrame b;
  b.hand_left = f.hand_left;
  b.hand_right = f.hand_right;
  b.shoulder_left = f.shoulder_left;
  b.shoulder_right = f.shoulder_right;
  b.shoulder_centre = f.shoulder_centre;
  b.hip_centre = f.hip_centre;
  return b;
}
#endif

/// Feeds one frame to the spotter and to the engine's window, both or neither, so the window
/// always holds the frames the spotter counted: the followed hand (the paper's descriptor), or
/// the body joints (DescriptorKind::kStatistics, Engine::PushBody; then every one of them
/// must be tracked). The engine's own bounds apply too (to the body-relative position with
/// DescriptorFrame::kBody: a hand more than max_abs_coordinate_m torso lengths from the hip is
/// refused, one on the hip is untracked).
template <class Model>
Status PushLive(Engine<Model>& engine, Spotter& spotter, const SpotterFrame& frame, Spot* due, bool* is_due) {
  BECKON_TRY(spotter.Check(frame));
#if BECKON_WITH_STATISTICS
  if (engine.config().descriptor.kind == DescriptorKind::kStatistics) {
    BECKON_TRY(engine.PushBody(ToBodyFrame(frame)));
    return spotter.Push(frame, due, is_due);
  }
#endif
  const bool body = engine.config().descriptor.frame == DescriptorFrame::kBody;
  BECKON_TRY(engine.PushFrame(body ? BodyRelative(frame) : frame.hand));
  return spotter.Push(frame, due, is_due);
}

/// The frames a spot's decision describes: first..due, at most kWindowFrames.
inline std::size_t SpotFrames(const Spot& s) {
  const std::uint32_t n = s.due - s.first + 1U;
  return n > kWindowFrames ? kWindowFrames : static_cast<std::size_t>(n);
}

// ---------------------------------------------------------------------------------------------
// Rejection
// ---------------------------------------------------------------------------------------------

/// Squared distance from xi to the nearest node (GNG) or entry (kNN); -1 when there is none.
template <std::size_t kCap>
float NearestDistanceSq(const GngModel<kCap>& model, const Descriptor& xi) {
  const Nearest n = model.gng().FindNearest(xi);
  return n.s1 == kNoNode ? -1.0F : n.d1_sq;
}
template <std::size_t kCap>
float NearestDistanceSq(const KnnModel<kCap>& model, const Descriptor& xi) {
  const NodeIndex s = model.Reference(xi);
  return s == kNoNode ? -1.0F : (model.entry(s) - xi).squaredNorm();
}

/// The rejection threshold (a distance, in scaled descriptor units): the q-quantile of the
/// pretraining data's nearest-node distances times `scale`. d_sq[0..count) are squared
/// distances; they are sorted in place (the caller's buffer: no heap). The quantile is the
/// nearest-rank one (the smallest value with at least q * count values at or below it).
/// kInvalidConfig for q outside (0, 1], scale outside (0, 100] or count 0; kNonFiniteInput
/// for a non-finite or negative entry (nothing is written then). O(count^2) worst case.
Status RejectionThreshold(float* d_sq, std::size_t count, float quantile, float scale, float* out);

/// True when xi is too far from every node to be any taught gesture: the robot must not move
/// and nothing may be learned from it. An empty model knows nothing: everything is unknown.
template <class Model>
bool IsUnknown(const Model& model, const Descriptor& xi, float threshold) {
  const float d_sq = NearestDistanceSq(model, xi);
  return d_sq < 0.0F || d_sq > threshold * threshold;
}

}  // namespace beckon
