#pragma once
// The sliding window of one joint: the last kWindowFrames positions, oldest first.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/types.h"

namespace beckon {

class Window {
 public:
  /// Appends a frame, dropping the oldest once full. O(1). The caller validates the frame.
  void Push(const Vec3& position) {
    frames_[head_] = position;
    head_ = static_cast<std::uint16_t>((head_ + 1U) % kWindowFrames);
    if (count_ < kWindowFrames) ++count_;
  }

  void Clear() {
    head_ = 0;
    count_ = 0;
  }

  bool full() const { return count_ == kWindowFrames; }
  std::size_t size() const { return count_; }

  /// Frame i in chronological order, 0 = oldest. Precondition: i < size().
  const Vec3& at(std::size_t i) const {
    const std::size_t oldest = full() ? head_ : 0U;
    return frames_[(oldest + i) % kWindowFrames];
  }

 private:
  Vec3 frames_[kWindowFrames] = {};
  std::uint16_t head_ = 0;
  std::uint16_t count_ = 0;
};

}  // namespace beckon
