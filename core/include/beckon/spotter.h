#pragma once
// Spotting gestures in a continuous stream (beyond-the-paper §3), and rejecting the ones the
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
  std::uint8_t reserved = 0;  ///< explicit padding

  Status Validate() const;
};
static_assert(sizeof(SpotterConfig) == 24, "SpotterConfig has no implicit padding");

/// One frame of the stream: the joint the descriptor follows and the two the spotter scales
/// by. Metres, sensor space; an all-zero joint is untracked.
struct SpotterFrame {
  Vec3 hand = Vec3::Zero();
  Vec3 hip_centre = Vec3::Zero();
  Vec3 shoulder_centre = Vec3::Zero();
};

/// A spotted movement whose window is complete.
struct Spot {
  std::uint32_t first = 0;   ///< first frame of the segment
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

  // Every member starts all zero, so that a static Spotter lives in .bss rather than carrying a
  // 984-byte initial image in flash (.data); until Init, config() is the default config.
  static constexpr SpotterConfig kDefaultConfig{};
  static constexpr SpotterConfig Zeroed() {
    SpotterConfig c;
    c.open_ratio = c.close_ratio = c.max_abs_coordinate_m = c.min_torso_m = 0.0F;
    c.smooth_frames = c.min_frames = c.max_frames = 0U;
    c.centre = static_cast<SpotCentre>(0);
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
};

/// The hand relative to the hip centre in torso lengths (DescriptorFrame::kBody). The frame
/// must pass Spotter::Check (a torso of at least min_torso_m).
inline Vec3 BodyRelative(const SpotterFrame& frame) {
  return (frame.hand - frame.hip_centre) / (frame.shoulder_centre - frame.hip_centre).norm();
}

/// Feeds one frame to the spotter and its hand to the engine's window, both or neither, so
/// the window always holds the frames the spotter counted. The engine's own bounds apply too
/// (to the body-relative position with DescriptorFrame::kBody: a hand more than
/// max_abs_coordinate_m torso lengths from the hip is refused, one on the hip is untracked).
template <class Model>
Status PushLive(Engine<Model>& engine, Spotter& spotter, const SpotterFrame& frame, Spot* due, bool* is_due) {
  BECKON_TRY(spotter.Check(frame));
  const bool body = engine.config().descriptor.frame == DescriptorFrame::kBody;
  BECKON_TRY(engine.PushFrame(body ? BodyRelative(frame) : frame.hand));
  return spotter.Push(frame, due, is_due);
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
