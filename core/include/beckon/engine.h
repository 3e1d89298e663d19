#pragma once
// The engine: one object that owns the window, the descriptor config and scratch, a model
// (GNG-Q or kNN) and the PRNG, all by value. Firmware places one in a `static`.
//
//   PushFrame(p)  x 150 -> Decide(&d) -> perform d.action -> Reward(r)
//
// Every call that returns an error has changed nothing. Decide while a decision is pending
// replaces it (the robot performed something else; the old one is never rewarded).

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "beckon/actions.h"
#include "beckon/descriptor.h"
#include "beckon/features.h"
#include "beckon/gng.h"
#include "beckon/models.h"
#include "beckon/rng.h"
#include "beckon/statistics.h"
#include "beckon/status.h"
#include "beckon/types.h"
#include "beckon/window.h"

namespace beckon {

struct EngineConfig {
  DescriptorConfig descriptor;
  GngConfig gng;
  LearnerConfig learner;
  /// Frames with a coordinate beyond +-this many metres are rejected (kInputOutOfRange).
  /// A Kinect sees at most about 8 m. (0, 1e6].
  float max_abs_coordinate_m = 20.0F;
  /// Scaled descriptors with a component beyond +-this are rejected. (0, 1e6].
  float max_abs_descriptor = 1000.0F;

  Status Validate() const;
};
static_assert(sizeof(EngineConfig) == (BECKON_WITH_STATISTICS ? 280 : 120), "EngineConfig has no implicit padding");

/// The features an engine config uses (features.h): its learner's and, with
/// DescriptorKind::kStatistics, the statistics descriptor. Validate refuses a config whose
/// features this build lacks (kUnsupportedFeature).
FeatureSet RequiredFeatures(const EngineConfig& config);

/// The largest rejection threshold an engine holds (far beyond any distance between scaled
/// descriptors bounded by max_abs_descriptor; squared, it stays finite).
inline constexpr float kMaxRejectionThreshold = 1e15F;

template <class Model>
class Engine {
 public:
  /// Validates config, seeds the PRNG and empties window and model. On error nothing changes.
  Status Init(const EngineConfig& config, std::uint64_t seed) {
    BECKON_TRY(config.Validate());
    config_ = config;
    rng_.Seed(seed);
#if BECKON_WITH_STATISTICS
    if (statistics()) {
      frames_.body = BodyWindow{};  // the window of this engine's descriptor, empty
    } else {
      frames_.instants = Window{};
    }
#else
    frames_.instants.Clear();
#endif
    has_pending_ = false;
    rejection_ = kNoRejection;
    return model_.Init(config_.gng, config_.learner, rng_);
  }

  /// Appends one joint position (metres). kNonFiniteInput / kInputOutOfRange change nothing.
  /// An all-zero frame (0, 0, 0) is how the sensors report a joint they lost (algorithm.md §9:
  /// untracked frames are gaps): kUntrackedFrame, nothing changes. The engine does not bridge
  /// gaps (it has no clock); the caller decides: the harness resamples and interpolates gaps
  /// of up to 5 frames before pushing, firmware may repeat the last frame or clear the window.
  /// An engine of the statistics descriptor takes body frames (PushBody) instead:
  /// kWrongDescriptor, nothing changes.
  Status PushFrame(const Vec3& position) {
    if (statistics()) return Status::kWrongDescriptor;
    BECKON_TRY(CheckVector(position, config_.max_abs_coordinate_m));
    if (position[0] == 0.0F && position[1] == 0.0F && position[2] == 0.0F) return Status::kUntrackedFrame;
    frames_.instants.Push(position);
    return Status::kOk;
  }

  /// Appends one frame of the body joints (metres) to the statistics descriptor's window
  /// (DescriptorKind::kStatistics; an engine of the paper's descriptor takes PushFrame's frames
  /// instead: kWrongDescriptor. The two windows share their storage). Refused frames
  /// (CheckBodyFrame: non-finite, beyond max_abs_coordinate_m, a joint untracked, a torso too
  /// short to scale by) change nothing.
#if BECKON_WITH_STATISTICS
  Status PushBody(const BodyFrame& frame) {
    if (!statistics()) return Status::kWrongDescriptor;
    BECKON_TRY(CheckBodyFrame(frame, config_.max_abs_coordinate_m));
    frames_.body.Push(frame);
    return Status::kOk;
  }
#endif

  /// Decides on the current window: descriptor, nearest entry, neighbourhood, action.
  /// kWindowNotFull changes nothing; a descriptor refused by DecideOn (non-finite or out of
  /// range after scaling) changes nothing either, except the descriptor scratch (working
  /// memory that holds nothing between calls).
  Status Decide(Decision* out) {
    Descriptor xi;
    BECKON_TRY(Describe(&xi));
    return DecideOn(xi, out);
  }

  /// The scaled descriptor of the current window, without deciding (rejection looks at it
  /// first: an unknown movement must not consume randomness or touch the model). Same errors
  /// and the same scratch use as Decide; writes *out only on success.
  Status Describe(Descriptor* out) {
    Descriptor raw;
    BECKON_TRY(DescribeUnscaled(&raw));
    *out = ScaleDescriptor(raw, config_.descriptor);
    return Status::kOk;
  }

  /// The current window's descriptor before scaling (metres and frames): what the ideal
  /// dataset adds its noise to (algorithm.md §1) before ScaleDescriptor. Firmware computes the
  /// descriptors of recorded takes with it, through the engine's own window and scratch
  /// (PushFrame x 150, then this). kWindowNotFull changes nothing; writes *out only on
  /// success; uses the scratch as Describe does.
  Status DescribeUnscaled(Descriptor* out) {
#if BECKON_WITH_STATISTICS
    if (statistics()) {
      if (!frames_.body.full()) return Status::kWindowNotFull;
      return ExtractStatistics(frames_.body, kWindowFrames, scratch_.statistics, out);
    }
#endif
    if (!frames_.instants.full()) return Status::kWindowNotFull;
    return ExtractInstants(frames_.instants, config_.descriptor, scratch_.instants, out);
  }

  /// The scaled descriptor of the last `frames` frames (a spotted segment, SpotFrames): the
  /// statistics descriptor describes exactly those (at most the frames its window holds, at
  /// least kMinStatisticsFrames, else kWindowNotFull); the paper's descriptor always describes
  /// its whole, full window. Same scratch use as Describe; writes *out only on success.
  Status DescribeLast(std::size_t frames, Descriptor* out) {
    Descriptor raw;
    BECKON_TRY(DescribeLastUnscaled(frames, &raw));
    *out = ScaleDescriptor(raw, config_.descriptor);
    return Status::kOk;
  }
  /// DescribeLast before scaling.
  Status DescribeLastUnscaled(std::size_t frames, Descriptor* out) {
#if BECKON_WITH_STATISTICS
    if (statistics()) {
      const std::size_t n = frames < frames_.body.size() ? frames : frames_.body.size();
      return ExtractStatistics(frames_.body, n, scratch_.statistics, out);
    }
#endif
    (void)frames;
    return DescribeUnscaled(out);
  }

  /// Decides on an already scaled descriptor (the harness path: datasets are descriptors).
  Status DecideOn(const Descriptor& xi, Decision* out) {
    BECKON_TRY(CheckVector(xi, config_.max_abs_descriptor));
    Decision d;
    BECKON_TRY(model_.Propose(xi, config_.learner, rng_, &d));
    return Pend(xi, d, out);
  }

  /// kNN models only: DecideOn(xi) with the neighbourhood model().Neighbours(xi, ...) gave
  /// earlier (valid until the next Pretrain). Identical decisions, without the O(memory)
  /// search; the members are checked, and a bad list changes nothing.
  Status DecideOnNeighbourhood(const Descriptor& xi, const NodeIndex* members, std::size_t count, Decision* out) {
    BECKON_TRY(CheckVector(xi, config_.max_abs_descriptor));
    Decision d;
    BECKON_TRY(model_.ProposeWith(members, count, config_.learner, rng_, &d));
    return Pend(xi, d, out);
  }

  /// Rewards the pending decision (kBad, kDone, kGood). Then the model adapts. kUnset, or a
  /// value cast from outside the enum, is kRewardOutOfRange (integers: RewardFromInt).
  Status Reward(beckon::Reward r) {
    if (!has_pending_) return Status::kNoPendingDecision;
    if (!IsGivenReward(r)) return Status::kRewardOutOfRange;
    has_pending_ = false;
    model_.Commit(pending_xi_, pending_, r, config_.learner, rng_);
    return Status::kOk;
  }

  /// Unsupervised training without action learning (GNG pretraining; kNN memory fill).
  /// Drops a pending decision.
  Status Pretrain(const Descriptor& xi) {
    BECKON_TRY(CheckVector(xi, config_.max_abs_descriptor));
    BECKON_TRY(model_.Pretrain(xi, config_.learner, rng_));
    has_pending_ = false;
    return Status::kOk;
  }

  /// Pretrain on the current window (a stream of frames pushed with PushFrame): Describe,
  /// then Pretrain, with the engine's own window and scratch, so firmware needs no second
  /// window to pretrain from its sensor or a recording. Errors as Describe, then as Pretrain;
  /// each leaves model, PRNG, window and pending decision as they were (the scratch aside).
  Status PretrainOnWindow() {
    Descriptor xi;
    BECKON_TRY(Describe(&xi));
    return Pretrain(xi);
  }

  /// Rejection (issue 10): a descriptor whose nearest node is farther than this (scaled
  /// descriptor units) is no taught gesture (IsUnknown, spotter.h). It is derived from the
  /// pretraining data (RejectionThreshold), learned state like the nodes, so the model image
  /// keeps it. kNonFiniteInput / kInputOutOfRange (negative, above kMaxRejectionThreshold)
  /// change nothing. Init and images without one leave none: rejection is off.
  Status SetRejectionThreshold(float threshold) {
    if (!std::isfinite(threshold)) return Status::kNonFiniteInput;
    if (!(threshold >= 0.0F && threshold <= kMaxRejectionThreshold)) return Status::kInputOutOfRange;
    rejection_ = threshold;
    return Status::kOk;
  }
  void ClearRejectionThreshold() { rejection_ = kNoRejection; }

  /// Changes the neighbourhood radius (config().learner.radius). Only a decision reads it:
  /// Init, Pretrain and Reward never do, so one pretrained engine, copied, can learn with
  /// each radius (the experiment protocol) as if each had been pretrained with its own.
  /// A value outside the enum is kInvalidConfig and changes nothing.
  Status SetRadius(Radius radius) {
    LearnerConfig learner = config_.learner;
    learner.radius = radius;
    BECKON_TRY(learner.Validate());
    config_.learner = learner;
    return Status::kOk;
  }
  bool has_rejection_threshold() const { return rejection_ >= 0.0F; }
  /// The threshold; meaningful when has_rejection_threshold().
  float rejection_threshold() const { return rejection_; }

  const EngineConfig& config() const { return config_; }
  /// The window of the paper's descriptor; an engine of the statistics descriptor has none
  /// (an empty one).
  const Window& window() const { return statistics() ? kNoWindow : frames_.instants; }
#if BECKON_WITH_STATISTICS
  /// The statistics descriptor's window; empty for an engine of the paper's descriptor.
  const BodyWindow& body_window() const { return statistics() ? frames_.body : kNoBodyWindow; }
#endif
  const Model& model() const { return model_; }
  const Rng& rng() const { return rng_; }
  bool has_pending() const { return has_pending_; }
  const Decision& pending() const { return pending_; }
  const Descriptor& pending_descriptor() const { return pending_xi_; }

 private:
  friend struct image::Access;  // the model image (internal/model_access.h) saves and restores state

  Status Pend(const Descriptor& xi, const Decision& d, Decision* out) {
    pending_xi_ = xi;
    pending_ = d;
    has_pending_ = true;
    if (out != nullptr) *out = d;
    return Status::kOk;
  }

  template <int kRows>
  static Status CheckVector(const Eigen::Matrix<float, kRows, 1>& v, float bound) {
    for (int i = 0; i < kRows; ++i) {
      if (!std::isfinite(v[i])) return Status::kNonFiniteInput;
    }
    for (int i = 0; i < kRows; ++i) {
      if (std::fabs(v[i]) > bound) return Status::kInputOutOfRange;
    }
    return Status::kOk;
  }

  // Working memory of one extraction, holding nothing between calls: one descriptor at a time
  // uses it, so the two descriptors share it.
  union Scratch {
    DescriptorScratch instants;
#if BECKON_WITH_STATISTICS
    StatisticsScratch statistics;
#endif
  };

  // The frames of the engine's descriptor: one window of the two at a time (Init picks it by
  // descriptor.kind), so the statistics descriptor costs its window minus the paper's (900 B),
  // not 2,704 B. Both are trivially copyable: an engine copies as before.
  union Frames {
    Frames() : instants() {}
    Window instants;
#if BECKON_WITH_STATISTICS
    BodyWindow body;
#endif
  };
  bool statistics() const {
#if BECKON_WITH_STATISTICS
    return config_.descriptor.kind == DescriptorKind::kStatistics;
#else
    return false;
#endif
  }
  static constexpr Window kNoWindow{};
#if BECKON_WITH_STATISTICS
  static constexpr BodyWindow kNoBodyWindow{};
#endif

  EngineConfig config_{};
  Frames frames_;
  Scratch scratch_{};
  Model model_;
  Rng rng_;
  static constexpr float kNoRejection = -1.0F;

  Descriptor pending_xi_ = Descriptor::Zero();
  Decision pending_{};
  float rejection_ = kNoRejection;  // < 0: no threshold
  bool has_pending_ = false;
};

/// The production engines.
using GngEngine = Engine<GngModel<kMaxNodes>>;
using KnnEngine = Engine<KnnModel<kKnnCapacity>>;

}  // namespace beckon
