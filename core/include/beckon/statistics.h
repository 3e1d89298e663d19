#pragma once
// The statistics descriptor (beyond the paper; `--descriptor statistics`): where both hands
// are, how far they move and how fast, relative to the body, over a window. 20 floats, like
// the paper's dynamic instants, so the GNG, the learners and the model image take either.
//
// The paper's descriptor follows one joint and keeps the moments of its five largest
// accelerations: it tells windows apart, but across people a gesture's instants scatter, so
// one gesture's GNG nodes mix with another's. Statistics of the whole window do not depend on
// when a peak happens, nor (much) on where the window sits, and describe both hands.
//
// For the last n frames of a BodyWindow:
//   1. torso length L = mean |shoulder centre - hip centre|; shoulder line u = mean of
//      (shoulder right - shoulder left) in the floor plane (x, z), cos t = u_x / |u|,
//      sin t = u_z / |u| (t = 0 if |u| = 0);
//   2. per hand and frame q = (hand - shoulder centre) / L, turned by -t about the vertical
//      axis (x' = cos t q_x + sin t q_z, y' = q_y, z' = -sin t q_x + cos t q_z): six
//      channels, each smoothed by two passes of the core's [1,4,6,4,1]/16 kernel;
//   3. features, in this order: the mean of each channel (right x', y', z', left x', y', z'),
//      its population standard deviation (same order), its mean |frame-to-frame step| times
//      kFrameRateHz (torso lengths per second, same order); then the mean and the standard
//      deviation of the smoothed distance between the hands (|H_R - H_L| / L).
// Scaling: each feature z-scored, (raw - offset) / scale, with constants fitted on the
// pretraining windows (FeatureScaling; the harness fits them, firmware fixes them).
//
// The window stores what step 1 and 2 need per frame, in fixed point (0.1 mm, int16): 18 bytes
// a frame, 2,700 bytes for 150 frames, so a Cortex-M keeps it in the RAM the paper's window
// and scratch take. A hand more than 3.2767 m from the shoulder centre is a tracking failure;
// its offset is clamped there.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/status.h"
#include "beckon/types.h"

namespace beckon {

/// The joints the statistics descriptor reads, for one frame. Metres, sensor space; an
/// all-zero joint is untracked.
struct BodyFrame {
  Vec3 hand_left = Vec3::Zero();
  Vec3 hand_right = Vec3::Zero();
  Vec3 shoulder_left = Vec3::Zero();
  Vec3 shoulder_right = Vec3::Zero();
  Vec3 shoulder_centre = Vec3::Zero();
  Vec3 hip_centre = Vec3::Zero();
};

/// Fixed-point unit of a BodyWindow: 0.1 mm.
inline constexpr float kBodyUnitsPerMetre = 10000.0F;
/// Torsos shorter than this (metres) are refused: nothing can be scaled by them.
inline constexpr float kMinTorsoM = 0.05F;
/// The fewest frames ExtractStatistics describes (the smoothing kernel and a step need them).
inline constexpr std::size_t kMinStatisticsFrames = 16;

/// One frame as the window keeps it: hands relative to the shoulder centre (right x, y, z,
/// left x, y, z), the torso length, and the shoulder line's x and z; all in 0.1 mm.
struct BodySample {
  std::int16_t hand[6];
  std::int16_t torso;
  std::int16_t shoulder_x;
  std::int16_t shoulder_z;
};
static_assert(sizeof(BodySample) == 18, "BodySample has no padding");

/// kOk if the frame can enter a BodyWindow, else kNonFiniteInput, kInputOutOfRange (a
/// coordinate beyond +-max_abs_m, or a torso shorter than kMinTorsoM) or kUntrackedFrame (a
/// joint all zero).
Status CheckBodyFrame(const BodyFrame& frame, float max_abs_m);

/// The last kWindowFrames body samples, oldest first.
class BodyWindow {
 public:
  /// Appends a frame (the caller checked it with CheckBodyFrame), dropping the oldest once full.
  void Push(const BodyFrame& frame);
  void Clear() {
    head_ = 0;
    count_ = 0;
  }
  bool full() const { return count_ == kWindowFrames; }
  std::size_t size() const { return count_; }
  /// Sample i in chronological order, 0 = oldest. Precondition: i < size().
  const BodySample& at(std::size_t i) const {
    const std::size_t oldest = full() ? head_ : 0U;
    return samples_[(oldest + i) % kWindowFrames];
  }

 private:
  BodySample samples_[kWindowFrames] = {};
  std::uint16_t head_ = 0;
  std::uint16_t count_ = 0;
};

/// Working memory of one extraction: one channel at a time.
struct StatisticsScratch {
  float channel[kWindowFrames];
};

/// Raw statistics descriptor of the last `frames` frames of the window
/// (kMinStatisticsFrames..size()); kWindowNotFull for fewer. Writes *raw only on success.
Status ExtractStatistics(const BodyWindow& window, std::size_t frames, StatisticsScratch& scratch, Descriptor* raw);

/// Per-feature z-scaling: scaled[k] = (raw[k] - offset[k]) / scale[k]. Zero bytes until fitted
/// (a static engine stays in .bss); a statistics config needs every scale > 0.
struct FeatureScaling {
  float offset[kDescriptorDim] = {};
  float scale[kDescriptorDim] = {};
};

}  // namespace beckon
