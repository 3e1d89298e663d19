#include "live/stream_clock.h"

namespace beckon::host {

StreamClock::Step StreamClock::Push(std::int64_t t_us) {
  Step step;
  if (!last_) {  // the stream's first frame sets the clock
    last_ = t_us;
    return step;
  }
  // Differences in unsigned arithmetic, then compared as signed: two int64 timestamps may lie
  // more than INT64_MAX apart (a hostile stream).
  const auto after = [](std::int64_t from, std::int64_t to, std::int64_t most) {
    if (to <= from) return false;
    return static_cast<std::uint64_t>(to) - static_cast<std::uint64_t>(from) <= static_cast<std::uint64_t>(most);
  };
  if (after(*last_, t_us, kOnClockUs)) {
    step.drop_held = held_.has_value();
    held_.reset();
    last_ = t_us;
    return step;
  }
  if (held_ && after(*held_, t_us, kFollowUs)) {
    step.pass_held = true;
    step.went_back = *held_ < *last_;
    ++jumps_;
    held_.reset();
    last_ = t_us;
    return step;
  }
  if (t_us == *last_ || after(t_us, *last_, kOnClockUs)) {
    step.drop = true;  // a repeated timestamp, or a small step back: never a clock of its own
    return step;
  }
  step.drop_held = held_.has_value();
  held_ = t_us;
  step.hold = true;
  return step;
}

bool StreamClock::Flush() {
  if (!held_) return false;
  const bool ahead = *held_ > *last_;
  if (ahead) {
    ++jumps_;
    last_ = *held_;
  }
  held_.reset();
  return ahead;
}

}  // namespace beckon::host
