#pragma once
// The sliding window of one joint: the last kWindowFrames positions, oldest first. Plain
// floats (trivially copyable): an engine keeps it in the same storage as the statistics
// descriptor's body window (engine.h).

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/types.h"

namespace beckon {

class Window {
 public:
  /// Appends a frame, dropping the oldest once full. O(1). The caller validates the frame.
  void Push(const Vec3& position) {
    for (std::size_t a = 0; a < 3; ++a) frames_[head_][a] = position[static_cast<Eigen::Index>(a)];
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
  Vec3 at(std::size_t i) const {
    const std::size_t oldest = full() ? head_ : 0U;
    const float* f = frames_[(oldest + i) % kWindowFrames];
    return Vec3(f[0], f[1], f[2]);
  }

 private:
  float frames_[kWindowFrames][3] = {};
  std::uint16_t head_ = 0;
  std::uint16_t count_ = 0;
};

}  // namespace beckon
