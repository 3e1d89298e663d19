#pragma once
// Status codes returned by every fallible core call. A call that returns anything but kOk
// has changed nothing.

#include <cstdint>

namespace beckon {

enum class [[nodiscard]] Status : std::uint8_t {
  kOk = 0,
  kInvalidConfig,       ///< a config field is outside its documented range
  kNonFiniteInput,      ///< NaN or ±Inf in a frame or descriptor
  kInputOutOfRange,     ///< a finite coordinate beyond the configured bound
  kWindowNotFull,       ///< decide before kWindowFrames frames were pushed
  kNoPendingDecision,   ///< reward without a decision to reward
  kRewardOutOfRange,    ///< reward not in {-1, 0, +1}
  kEmptyModel,          ///< the kNN memory holds nothing to decide with
  kCapacityExhausted,   ///< a fixed-capacity store is full (kNN memory)
  kBufferTooSmall,      ///< a caller buffer cannot hold the result
  kBadMagic,            ///< model image: not a beckon image
  kBadVersion,          ///< model image: unsupported format version
  kBadChecksum,         ///< model image: CRC-32 mismatch
  kConfigMismatch,      ///< model image: learned with a different config
  kCorruptImage,        ///< model image: a field fails validation (flags, reserved, bounds)
  kUntrackedFrame,      ///< an all-zero frame: the sensor lost the joint (a gap, algorithm.md §9)
  kTruncatedImage,      ///< model image: shorter than its header says
  kWrongModelKind,      ///< model image: a GNG image for a kNN engine or the reverse
  kCapacityMismatch,    ///< model image: saved by a model of another capacity
  kImageNonFinite,      ///< model image: NaN or Inf in a weight, error, pose or entry
  kImageBadReward,      ///< model image: a reward not in {-1, 0, +1, unset}
  kImageBadCount,       ///< model image: node / entry count disagrees with the slots
  kImageBadEdge,        ///< model image: an edge age beyond max_age, or to a dead slot
  kStorageError,        ///< model store: the storage device reported an error
  kNoStoredModel,       ///< model store: no slot holds a valid image
  /// a config (or a model image's) needs a feature this build left out (features.h,
  /// config.h's BECKON_WITH_* switches)
  kUnsupportedFeature,
  /// frames of the other descriptor: PushFrame on an engine of the statistics descriptor,
  /// PushBody on one of the paper's
  kWrongDescriptor,
  /// vocabulary: more gestures than its capacity (an Add, or a model image's vocabulary
  /// beyond the build's BECKON_MAX_GESTURES)
  kVocabularyFull,
  kDuplicateGesture,  ///< vocabulary: a gesture of that key is there already
  kGoalOutsideWorld,  ///< vocabulary: a goal beyond the world, a heading outside [-pi, pi], or not finite
  kBadGestureName,    ///< vocabulary: a key or title empty, too long, or with a character not allowed
};

/// A short, stable name for a status ("ok", "window-not-full", ...). Never null.
const char* StatusName(Status status);

inline constexpr bool Ok(Status s) { return s == Status::kOk; }

}  // namespace beckon

/// Propagate a non-ok status to the caller.
#define BECKON_TRY(expr)                                        \
  do {                                                          \
    const ::beckon::Status beckon_try_status_ = (expr);         \
    if (beckon_try_status_ != ::beckon::Status::kOk) return beckon_try_status_; \
  } while (0)
