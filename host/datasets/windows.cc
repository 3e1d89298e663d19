// Resampling to 30 Hz and cutting kWindowFrames windows (docs/algorithm.md §9).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "beckon/descriptor.h"
#include "formats/streams.h"
#include "beckon/spotter.h"

namespace beckon::host {
namespace {

// Longest span Resample accepts: a day at 30 Hz is 2.6 million frames. Longer spans come
// from corrupt timestamps and would otherwise ask for an absurd allocation.
constexpr std::int64_t kMaxSpanUs = 24LL * 3600 * 1000000;

constexpr std::size_t kHalfWindow = kWindowFrames / 2;

// (a - b) in seconds, without int64 overflow: timestamps are read as any int64, so two of
// one recording can be more than INT64_MAX apart. Exact below 2^53 us (285 years).
double SecondsBetween(std::int64_t a, std::int64_t b) { return (static_cast<double>(a) - static_cast<double>(b)) * 1e-6; }

std::string Seconds(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", seconds);
  return buffer;
}

// The core's [1,4,6,4,1]/16 pass (descriptor.h), once per axis.
std::vector<Point3> Smooth(const std::vector<Point3>& frames) {
  std::vector<Point3> out = frames;
  std::vector<float> axis(frames.size());
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < frames.size(); ++i) axis[i] = frames[i][a];
    GaussianSmoothInPlace(axis.data(), axis.size(), 1);
    for (std::size_t i = 0; i < frames.size(); ++i) out[i][a] = axis[i];
  }
  return out;
}

// The tracks a choice needs (one, or both hands), all on the recording's shared time base.
struct ChoiceTracks {
  std::vector<Track> tracks;
  std::vector<Track> body;  // DescriptorKind::kStatistics: the joints of a BodyFrame, in its order
  std::string error;  // why there are none
};

// The joints of a BodyFrame, in the order of its members.
constexpr Joint kBodyJoints[] = {Joint::kHandLeft, Joint::kHandRight, Joint::kShoulderLeft,
                                 Joint::kShoulderRight, Joint::kShoulderCenter, Joint::kHipCenter};

Track BodyRelativeTrack(const Recording& recording, const Track& joint, const Track& hip, const Track& shoulder);

ChoiceTracks TracksFor(const Recording& recording, const JointChoice& choice, DescriptorFrame frame,
                       DescriptorKind kind) {
  ChoiceTracks out;
  try {
    if (kind == DescriptorKind::kStatistics) out.body = BodyTracks(recording);
    if (choice.is_active_hand()) {
      out.tracks.push_back(Resample(recording, Joint::kHandLeft));
      out.tracks.push_back(Resample(recording, Joint::kHandRight));
    } else {
      out.tracks.push_back(Resample(recording, choice.joint()));
    }
    if (frame == DescriptorFrame::kBody) {
      const Track hip = Resample(recording, Joint::kHipCenter);
      const Track shoulder = Resample(recording, Joint::kShoulderCenter);
      for (Track& t : out.tracks) t = BodyRelativeTrack(recording, t, hip, shoulder);
    }
  } catch (const std::invalid_argument& e) {
    out.tracks.clear();
    out.body.clear();
    out.error = e.what();
  }
  return out;
}

RecordedWindow Reject(RecordedWindow window, WindowStatus status, std::string reason) {
  window.status = status;
  window.reason = std::move(reason);
  window.frames.clear();
  return window;
}

// Cuts the window centred on `tag`, or for tag = nullopt the one centred in the track (a take).
RecordedWindow Cut(const Recording& recording, const ChoiceTracks& tracks, const JointChoice& choice,
           const std::optional<Tag>& tag) {
  RecordedWindow window;
  window.file = recording.path;
  window.tag = tag;
  window.tags_path = tag ? recording.tags_path : std::string();
  window.joint = choice.is_active_hand() ? Joint::kHandRight : choice.joint();
  const std::int64_t file_t0 = recording.timestamps_us.empty() ? 0 : recording.timestamps_us.front();
  if (tracks.tracks.empty()) return Reject(window, WindowStatus::kNoJoint, tracks.error);

  const Track& base = tracks.tracks.front();
  const std::size_t n = base.size();
  const double base_offset_s = SecondsBetween(base.t0_us, file_t0);
  window.centre_s = tag ? SecondsBetween(tag->timestamp_us, file_t0)
                        : base_offset_s + static_cast<double>(n > 0 ? n - 1 : 0) * 0.5 / base.rate_hz;
  if (n < kWindowFrames) {
    return Reject(window, WindowStatus::kTrackTooShort,
                  "the tracked part of the recording resamples to " + std::to_string(n) + " frames at " +
                      std::to_string(base.rate_hz) + " Hz, fewer than the " + std::to_string(kWindowFrames) +
                      " a window needs");
  }
  std::size_t first = (n - kWindowFrames) / 2;
  std::string how = "take: the middle " + std::to_string(kWindowFrames) + " of " + std::to_string(n) + " frames";
  if (tag) {
    const std::optional<std::size_t> centre = base.NearestFrame(tag->timestamp_us);
    if (!centre) {
      return Reject(window, WindowStatus::kTagOutsideTrack,
                    "the tag lies outside the span in which the skeleton is tracked (" + Seconds(base_offset_s) +
                        " to " + Seconds(SecondsBetween(base.end_us, file_t0)) + ")");
    }
    const std::size_t lowest = *centre >= kHalfWindow ? *centre - kHalfWindow : 0;
    first = std::min(lowest, n - kWindowFrames);
    how = "tag frame " + std::to_string(*centre) + " at window frame " + std::to_string(*centre - first);
    if (*centre < kHalfWindow || first != *centre - kHalfWindow) how += " (shifted inward)";
  }
  window.first_frame = first;

  std::vector<const Track*> checked;
  for (const Track& track : tracks.tracks) checked.push_back(&track);
  for (const Track& track : tracks.body) checked.push_back(&track);
  for (const Track* each : checked) {
    const Track& track = *each;
    if (track.size() != n) {
      window.joint = track.joint;
      return Reject(window, WindowStatus::kNoJoint, std::string(JointName(track.joint)) + " resamples to other frames than " +
                                                        std::string(JointName(base.joint)));
    }
    std::optional<std::size_t> lo;
    std::size_t hi = 0;
    for (std::size_t i = 0; i < kWindowFrames; ++i) {
      if (track.valid[first + i] != 0) continue;
      if (!lo) lo = i;
      hi = i;
    }
    if (!lo) continue;
    const auto offset_s = [&](std::size_t i) {
      return SecondsBetween(track.TimeOfFrame(first + i), file_t0);
    };
    std::string reason = std::string(JointName(track.joint)) + " is untracked for longer than " +
                         std::to_string(kMaxGapFrames) + " frames inside the window (window frames " +
                         std::to_string(*lo) + ".." + std::to_string(hi) + ", " + Seconds(offset_s(*lo)) + " to " +
                         Seconds(offset_s(hi)) + ")";
    if (choice.is_active_hand()) reason += "; active-hand needs both hands";
    if (!tracks.body.empty()) reason += "; the statistics descriptor needs both hands, both shoulders, the shoulder and hip centres";
    window.joint = track.joint;
    return Reject(window, WindowStatus::kGap, reason);
  }

  const auto slice = [first](const Track& track) {
    const auto begin = track.positions.begin() + static_cast<std::ptrdiff_t>(first);
    return std::vector<Point3>(begin, begin + static_cast<std::ptrdiff_t>(kWindowFrames));
  };
  window.frames = slice(tracks.tracks.back());  // the named joint, or HAND_RIGHT for active-hand
  if (!tracks.body.empty()) {
    window.body.resize(kWindowFrames);
    for (std::size_t i = 0; i < kWindowFrames; ++i) (void)BodyFrameAt(tracks.body, first + i, &window.body[i]);
  }
  window.joint = tracks.tracks.back().joint;
  if (choice.is_active_hand()) {
    std::vector<Point3> left = slice(tracks.tracks.front());
    const double left_m = SmoothedPathLength(left);
    const double right_m = SmoothedPathLength(window.frames);
    char lengths[96];
    std::snprintf(lengths, sizeof lengths, "; active hand by smoothed path: left %.3f m, right %.3f m", left_m,
                  right_m);
    how += lengths;
    if (left_m > right_m) {  // ties go to the right hand
      window.frames = std::move(left);
      window.joint = Joint::kHandLeft;
    }
  }
  window.reason = std::move(how);
  return window;
}

}  // namespace

std::optional<std::size_t> Track::NearestFrame(std::int64_t t_us) const {
  if (positions.empty()) return std::nullopt;
  const double half_period_us = 0.5 * period_us();
  const auto t = static_cast<double>(t_us);
  if (t < static_cast<double>(t0_us) - half_period_us || t > static_cast<double>(end_us) + half_period_us) {
    return std::nullopt;
  }
  const double k = std::floor(static_cast<double>(t_us - t0_us) * rate_hz / 1.0e6 + 0.5);
  return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(positions.size() - 1)));
}

namespace {

// BodyRelativeTrack with the body joints already resampled (once per recording).
Track BodyRelativeTrack(const Recording& recording, const Track& joint, const Track& hip, const Track& shoulder) {
  if (hip.size() != joint.size() || shoulder.size() != joint.size()) {  // one time base per recording
    throw std::invalid_argument(recording.path + ": the body joints resample to other frames than " + std::string(JointName(joint.joint)));
  }
  Track out = joint;
  const float min_torso_m = SpotterConfig{}.min_torso_m;
  const auto vec = [](const Point3& p) { return Vec3(p[0], p[1], p[2]); };
  for (std::size_t k = 0; k < out.size(); ++k) {
    const SpotterFrame f{vec(joint.positions[k]), vec(hip.positions[k]), vec(shoulder.positions[k])};
    const bool torso = (f.shoulder_centre - f.hip_centre).norm() >= min_torso_m;
    out.valid[k] = joint.valid[k] != 0 && hip.valid[k] != 0 && shoulder.valid[k] != 0 && torso ? 1U : 0U;
    if (out.valid[k] == 0) continue;
    const Vec3 b = BodyRelative(f);
    out.positions[k] = {b.x(), b.y(), b.z()};
  }
  return out;
}

}  // namespace

Track BodyRelativeTrack(const Recording& recording, const Track& joint) {
  return BodyRelativeTrack(recording, joint, Resample(recording, Joint::kHipCenter),
                           Resample(recording, Joint::kShoulderCenter));
}

Track Resample(const Recording& recording, Joint joint) {
  const std::optional<std::size_t> column = recording.JointIndex(joint);
  if (!column) {
    throw std::invalid_argument(recording.path + ": the recording has no joint " + std::string(JointName(joint)));
  }
  if (!recording.IsConsistent()) {
    throw std::invalid_argument(recording.path + ": positions and tracked flags do not match frames x joints");
  }
  Track track;
  track.joint = joint;
  const std::vector<std::int64_t>& ts = recording.timestamps_us;
  const std::size_t joints = recording.joint_count();
  const auto any_tracked = [&](std::size_t f) {
    const auto row = recording.tracked.begin() + static_cast<std::ptrdiff_t>(f * joints);
    return std::find(row, row + static_cast<std::ptrdiff_t>(joints), std::uint8_t{1}) !=
           row + static_cast<std::ptrdiff_t>(joints);
  };
  std::size_t first = 0;
  while (first < ts.size() && !any_tracked(first)) ++first;
  if (first == ts.size()) return track;  // no skeleton anywhere: an empty track
  std::size_t last = ts.size() - 1;
  while (!any_tracked(last)) --last;

  track.t0_us = ts[first];
  track.end_us = ts[last];
  // In unsigned arithmetic: the difference of two int64 timestamps may not fit an int64.
  const std::uint64_t span_unsigned = static_cast<std::uint64_t>(ts[last]) - static_cast<std::uint64_t>(ts[first]);
  if (span_unsigned > static_cast<std::uint64_t>(kMaxSpanUs)) {
    throw std::invalid_argument(recording.path + ": the tracked span is " + std::to_string(span_unsigned / 1000000) +
                                " s long; resampling is limited to 24 h (corrupt timestamps?)");
  }
  const auto span_us = static_cast<std::int64_t>(span_unsigned);
  // Frames k with round(k * 1e6 / rate) <= span, i.e. k * 2e6 < (2 * span + 1) * rate.
  const auto n = static_cast<std::size_t>(((2 * span_us + 1) * track.rate_hz - 1) / 2000000 + 1);
  track.positions.assign(n, Point3{});
  track.valid.assign(n, 0);

  std::vector<std::size_t> samples;  // frames where this joint is tracked
  for (std::size_t f = first; f <= last; ++f) {
    if (recording.is_tracked(f, *column)) samples.push_back(f);
  }
  if (samples.empty()) return track;
  const auto time = [&](std::size_t i) { return ts[samples[i]]; };
  std::size_t s = 0;  // time(s) <= t < time(s + 1)
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t t = track.TimeOfFrame(k);
    if (t < time(0)) continue;  // before the joint's first tracked sample
    while (s + 1 < samples.size() && time(s + 1) <= t) ++s;
    const Point3& a = recording.position(samples[s], *column);
    if (time(s) == t) {
      track.positions[k] = a;
      track.valid[k] = 1;
      continue;
    }
    if (s + 1 == samples.size()) break;  // after the joint's last tracked sample
    const std::int64_t step_us = time(s + 1) - time(s);
    // round(step / period) - 1 missing frames, in integers: (2 * step * rate + 1e6) / 2e6 - 1.
    const std::int64_t gap_frames = (2 * step_us * track.rate_hz + 1000000) / 2000000 - 1;
    if (gap_frames > kMaxGapFrames) continue;
    const Point3& b = recording.position(samples[s + 1], *column);
    const double w = static_cast<double>(t - time(s)) / static_cast<double>(step_us);
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double va = static_cast<double>(a[axis]);
      track.positions[k][axis] = static_cast<float>(va + w * (static_cast<double>(b[axis]) - va));
    }
    track.valid[k] = 1;
  }
  return track;
}

std::string_view WindowStatusName(WindowStatus status) {
  switch (status) {
    case WindowStatus::kAccepted:
      return "accepted";
    case WindowStatus::kNoJoint:
      return "no-joint";
    case WindowStatus::kTrackTooShort:
      return "track-too-short";
    case WindowStatus::kTagOutsideTrack:
      return "tag-outside-track";
    case WindowStatus::kGap:
      return "gap";
  }
  return "?";
}

std::string RecordedWindow::Describe() const {
  std::string out;
  if (tag) {
    // The recording first: with a tagstream beside it, the tag's line is in that other file.
    const std::string at = tags_path + ":" + std::to_string(tag->line);
    out = tags_path == file ? at + ": tag \"" : file + ": tag \"";
    if (tag->msrc_gesture_id) out += "G" + std::to_string(*tag->msrc_gesture_id) + " ";
    out += tag->gesture + "\" at " + Seconds(centre_s);
    if (tags_path != file) out += " (" + at + ")";
  } else {
    out = file + ": take centred at " + Seconds(centre_s);
  }
  out += accepted() ? ": accepted (" + std::string(JointName(joint)) + "): "
                    : ": rejected (" + std::string(WindowStatusName(status)) + "): ";
  return out + reason;
}

std::vector<Track> BodyTracks(const Recording& recording) {
  std::vector<Track> out;
  for (Joint j : kBodyJoints) out.push_back(Resample(recording, j));
  return out;
}

bool BodyFrameAt(const std::vector<Track>& body, std::size_t k, BodyFrame* out) {
  Vec3* joints[] = {&out->hand_left, &out->hand_right, &out->shoulder_left, &out->shoulder_right, &out->shoulder_centre,
                    &out->hip_centre};
  if (body.size() != 6) return false;
  for (std::size_t j = 0; j < 6; ++j) {
    if (k >= body[j].size() || body[j].valid[k] == 0) return false;
    const Point3& p = body[j].positions[k];
    *joints[j] = Vec3(p[0], p[1], p[2]);
  }
  return true;
}

std::vector<RecordedWindow> TagWindows(const Recording& recording, const JointChoice& choice, DescriptorFrame frame,
                                       DescriptorKind kind) {
  const ChoiceTracks tracks = TracksFor(recording, choice, frame, kind);
  std::vector<RecordedWindow> windows;
  windows.reserve(recording.tags.size());
  for (const Tag& tag : recording.tags) windows.push_back(Cut(recording, tracks, choice, tag));
  return windows;
}

RecordedWindow TakeWindow(const Recording& recording, const JointChoice& choice, DescriptorFrame frame,
                          DescriptorKind kind) {
  return Cut(recording, TracksFor(recording, choice, frame, kind), choice, std::nullopt);
}

std::vector<RecordedWindow> CutWindows(const Recording& recording, const JointChoice& choice, DescriptorFrame frame,
                                       DescriptorKind kind) {
  const bool tagged = recording.format == StreamFormat::kMsrc12 ||
                      (recording.format == StreamFormat::kBeckonCsv && !recording.tags.empty());
  if (tagged) return TagWindows(recording, choice, frame, kind);
  return {TakeWindow(recording, choice, frame, kind)};
}

double SmoothedPathLength(const std::vector<Point3>& frames) {
  if (frames.size() < 2) return 0.0;
  const std::vector<Point3> smooth = Smooth(frames);
  double length = 0.0;
  for (std::size_t i = 1; i < smooth.size(); ++i) {
    double squared = 0.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double d = static_cast<double>(smooth[i][a]) - static_cast<double>(smooth[i - 1][a]);
      squared += d * d;
    }
    length += std::sqrt(squared);
  }
  return length;
}

}  // namespace beckon::host
