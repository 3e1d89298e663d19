#include "beckon/status.h"

namespace beckon {

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidConfig: return "invalid-config";
    case Status::kNonFiniteInput: return "non-finite-input";
    case Status::kInputOutOfRange: return "input-out-of-range";
    case Status::kWindowNotFull: return "window-not-full";
    case Status::kNoPendingDecision: return "no-pending-decision";
    case Status::kRewardOutOfRange: return "reward-out-of-range";
    case Status::kEmptyModel: return "empty-model";
    case Status::kCapacityExhausted: return "capacity-exhausted";
    case Status::kBufferTooSmall: return "buffer-too-small";
    case Status::kBadMagic: return "bad-magic";
    case Status::kBadVersion: return "bad-version";
    case Status::kBadChecksum: return "bad-checksum";
    case Status::kConfigMismatch: return "config-mismatch";
    case Status::kCorruptImage: return "corrupt-image";
    case Status::kUntrackedFrame: return "untracked-frame";
    case Status::kTruncatedImage: return "truncated-image";
    case Status::kWrongModelKind: return "wrong-model-kind";
    case Status::kCapacityMismatch: return "capacity-mismatch";
    case Status::kImageNonFinite: return "image-non-finite";
    case Status::kImageBadReward: return "image-bad-reward";
    case Status::kImageBadCount: return "image-bad-count";
    case Status::kImageBadEdge: return "image-bad-edge";
    case Status::kStorageError: return "storage-error";
    case Status::kNoStoredModel: return "no-stored-model";
    case Status::kUnsupportedFeature: return "unsupported-feature";
    case Status::kWrongDescriptor: return "wrong-descriptor";
    case Status::kVocabularyFull: return "vocabulary-full";
    case Status::kDuplicateGesture: return "duplicate-gesture";
    case Status::kGoalOutsideWorld: return "goal-outside-world";
    case Status::kBadGestureName: return "bad-gesture-name";
  }
  return "unknown-status";
}

}  // namespace beckon
