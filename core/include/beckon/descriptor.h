#pragma once
// Spec §1: a 150-frame window of one joint -> five dynamic instants (DIs) -> 20 floats.
//
//   smooth ([1,4,6,4,1]/16, clamped ends) -> evolve (7 more passes, or Perona-Malik)
//   -> acceleration a[t] = p[t+1] - 2p[t] + p[t-1] -> A[t] = |a[t]|
//   -> the five largest strict local maxima in [2, 147] (fill rule if fewer)
//   -> chronological (x, y, z, frame) per DI -> [0, 1] scaling per type.
//
// Extraction yields the raw (unscaled) descriptor; the scaling ranges are input (the harness
// computes them from a dataset with ScalingAccumulator, firmware fixes them in its config).

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/rng.h"
#include "beckon/statistics.h"
#include "beckon/status.h"
#include "beckon/types.h"
#include "beckon/window.h"

namespace beckon {

/// How the "evolution time of seven time steps" is read (algorithm.md §1 step 2, INTERPRETED).
enum class Evolution : std::uint8_t {
  kLinear,       ///< default: the Gaussian pass repeated evolution_steps more times
  kPeronaMalik,  ///< option: evolution_steps Perona-Malik iterations after the first pass
};

/// How coordinate scaling ranges are computed from a dataset (algorithm.md §1 step 8, INTERPRETED).
enum class Scaling : std::uint8_t {
  kPooled,   ///< default: one min/max over x, y and z (keeps the 3-D geometry)
  kPerAxis,  ///< option: one min/max per axis
};

/// The space the followed joint's positions are described in (algorithm.md §3, spotting).
enum class DescriptorFrame : std::uint8_t {
  kSensor,  ///< default (the paper): metres in sensor space, as the sensor reports the joint
  kBody,    ///< option: (joint - hip centre) / |shoulder centre - hip centre|, in torso lengths,
            ///< so a person standing elsewhere or of another size describes a gesture alike.
            ///< Needs the two body joints: PushLive (spotter.h) makes these positions.
};

/// What a window is described by (`--descriptor`).
enum class DescriptorKind : std::uint8_t {
  kDynamicInstants,  ///< default (the paper, algorithm.md §1): five dynamic instants of one joint
  kStatistics,  ///< option (beyond the paper): window statistics of both hands (statistics.h)
};

/// [0, 1] scaling ranges: v' = (v - min) / (max - min). Pooled ranges have three equal
/// coordinate ranges. Every max must exceed its min.
struct ScalingRanges {
  float coord_min[3] = {0.0F, 0.0F, 0.0F};  ///< metres, per axis x, y, z
  float coord_max[3] = {1.0F, 1.0F, 1.0F};  ///< metres
  float frame_min = 0.0F;                   ///< frame index
  float frame_max = static_cast<float>(kWindowFrames - 1);
};

struct DescriptorConfig {
  Evolution evolution = Evolution::kLinear;
  /// Evolution steps after the first smoothing pass, 0..64 (the paper: 7).
  std::uint8_t evolution_steps = 7;
  DescriptorFrame frame = DescriptorFrame::kSensor;
  DescriptorKind kind = DescriptorKind::kDynamicInstants;
  /// Perona-Malik step size, (0, 0.25] (stable for <= 0.25).
  float pm_lambda = 0.25F;
  /// kInstants: fixed by firmware; computed from a dataset by the harness (ScalingAccumulator).
  ScalingRanges ranges;
#if BECKON_WITH_STATISTICS
  /// kStatistics: the z-scaling of each feature (finite offsets, finite scales > 0); fixed by
  /// firmware, fitted on the pretraining windows by the harness. (Not compiled in without the
  /// statistics descriptor: the model image then holds zeros in its place.)
  FeatureScaling features;
#endif

  Status Validate() const;
};
static_assert(sizeof(DescriptorConfig) == (BECKON_WITH_STATISTICS ? 200 : 40), "DescriptorConfig has no implicit padding");

/// Working memory of one extraction. It lives in the engine (static RAM), not on the stack:
/// the stack budget of an engine call is 2 KiB. A[t] = |a[t]| is computed from the positions
/// where it is compared, not kept (600 B less).
struct DescriptorScratch {
  float position[kWindowFrames][3];  ///< smoothed positions, chronological
#if BECKON_WITH_PERONA_MALIK
  float gradient[kWindowFrames - 1];  ///< MedianAbsGradient's work space (the option only)
#endif
};

/// Frames of the five chosen DIs, chronological.
struct InstantFrames {
  std::uint16_t frame[kInstants];
};

/// One [1,4,6,4,1]/16 pass over count values spaced stride floats apart, in place, with
/// replicate (clamp) padding of two samples at each end. Any count (the descriptor's is
/// kWindowFrames; the harness smooths whole recordings with it too).
void GaussianSmoothInPlace(float* values, std::size_t count, std::size_t stride);

#if BECKON_WITH_PERONA_MALIK
/// One Perona-Malik iteration in place (algorithm.md §1 option), conductance exp(-(g/K)^2),
/// replicate ends. K <= 0 means no diffusion.
void PeronaMalikInPlace(float* values, std::size_t count, std::size_t stride, float lambda, float k);
#endif

#if BECKON_WITH_PERONA_MALIK
/// Median of |x[t+1] - x[t]| over count values spaced stride floats apart (the upper one of
/// the two middle values when count - 1 is even; 0 for count < 2): the Perona-Malik K of an
/// axis. buf: count - 1 floats of work space.
float MedianAbsGradient(const float* values, std::size_t count, std::size_t stride, float* buf);
#endif

/// Picks the five DIs from A[0..count) (algorithm.md §1 steps 5-6): strict local maxima
/// A[t] > A[t-1] and A[t] >= A[t+1] for t in [2, count-3], the five largest (ties: earlier
/// frame); if fewer than five, the largest remaining frames not adjacent to a chosen one;
/// if still short, the last chosen repeated. Output is chronological.
InstantFrames SelectInstants(const float* accel, std::size_t count);

/// Raw descriptor of a full window: smoothed (x, y, z) and frame index of each DI.
/// Returns kWindowNotFull if the window is not full. Uses scratch; writes raw (and frames
/// when not null) only on success.
Status ExtractInstants(const Window& window, const DescriptorConfig& config, DescriptorScratch& scratch,
                       Descriptor* raw, InstantFrames* frames = nullptr);

/// Scales a raw descriptor: kInstants to [0, 1] with the config's ranges (values outside the
/// ranges scale outside [0, 1]; they are not clamped), kStatistics by its feature scaling.
Descriptor ScaleDescriptor(const Descriptor& raw, const DescriptorConfig& config);

/// The ideal dataset's copy of an exemplar (algorithm.md §1): every raw field times (1 + u),
/// u ~ U[-margin, margin) drawn independently, component by component. The one noise rule
/// of the harness's ideal dataset, the firmware example's pretraining and the test data.
Descriptor NoisyCopy(const Descriptor& exemplar, float margin, Rng& rng);

/// Accumulates scaling ranges over raw descriptors (a dataset, or a firmware calibration).
class ScalingAccumulator {
 public:
  void Add(const Descriptor& raw);
  std::size_t count() const { return count_; }
  /// Ranges for the given mode; kInvalidConfig if nothing was added or a range is empty.
  Status Ranges(Scaling mode, ScalingRanges* out) const;

 private:
  float min_[4] = {0.0F, 0.0F, 0.0F, 0.0F};  // x, y, z, frame
  float max_[4] = {0.0F, 0.0F, 0.0F, 0.0F};
  std::size_t count_ = 0;
};

}  // namespace beckon
