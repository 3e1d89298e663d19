#pragma once
// The clock of a live stream (issue 22, "stream faults cost only themselves"): which frames
// follow the stream's own clock. A sensor's timestamps advance by a frame period; a corrupted
// one (a frame far ahead or far behind) must cost that frame alone, not every good frame until
// the stream catches up with it, and a stream whose clock really moved (a pause in the sensor,
// a clock that restarted) must be followed after one frame, not dropped to its end.
//
// A frame is *on the clock* when it comes after the last frame passed on by at most
// kOnClockUs. A frame that repeats or slightly precedes the last one is dropped at once (it can
// never start a clock of its own). Any other frame (further ahead, or further behind) is held
// back, and the next frame decides:
//   - on the clock: the held frame was an outlier, dropped; this one is passed on;
//   - following the held frame (after it by at most kFollowUs): the stream's clock moved there;
//     both are passed on, the held one first (if the clock went back, a new segment starts);
//   - neither: the held frame is dropped and this one is held instead.
// Frames are passed on in the order they came; a frame the clock confirms is late by one
// frame at most. Only times are looked at: the caller keeps the frames.

#include <cstdint>
#include <optional>

namespace beckon::host {

class StreamClock {
 public:
  /// Six 30 Hz periods: beyond the gap the resampler bridges (kMaxGapFrames missing frames),
  /// further than any real recording's step (MSRC-12: at most 122 ms but for one 2 s pause).
  static constexpr std::int64_t kOnClockUs = 200000;
  /// A frame confirms a held one when it follows it by at most this (streams down to 1 Hz).
  static constexpr std::int64_t kFollowUs = 1000000;

  /// What to do with the frame just pushed (and the one held before it, if any).
  struct Step {
    bool drop_held = false;  ///< the frame held before is dropped: it was off the clock (report it)
    bool pass_held = false;  ///< the frame held before is passed on first: the clock moved to it
    bool went_back = false;  ///< ... and the clock went back: a new segment starts with it
    bool hold = false;       ///< this frame is held back until the next one decides
    bool drop = false;       ///< this frame is dropped now: its timestamp repeats or precedes the clock's
    /// Otherwise (neither hold nor drop) this frame is passed on.
    bool pass() const { return !hold && !drop; }
  };

  /// Decides about a frame with this timestamp (see the file comment).
  Step Push(std::int64_t t_us);
  /// The end of the stream or of a segment: a frame still held is passed on when it lies
  /// ahead of the clock (true), dropped otherwise (false). Afterwards nothing is held.
  bool Flush();
  /// A new stream: no clock yet, nothing held.
  void Reset() {
    last_.reset();
    held_.reset();
  }

  /// The last frame passed on, and the held one.
  std::optional<std::int64_t> last() const { return last_; }
  std::optional<std::int64_t> held() const { return held_; }
  /// Times the clock moved to a held frame (forward or back).
  std::uint64_t jumps() const { return jumps_; }

 private:
  std::optional<std::int64_t> last_;
  std::optional<std::int64_t> held_;
  std::uint64_t jumps_ = 0;
};

}  // namespace beckon::host
