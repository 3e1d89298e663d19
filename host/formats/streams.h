#pragma once
// Recorded joint streams for the host harness (issue 3 §1, docs/algorithm.md §9):
//
//   file ─▶ Recording      (every frame, every joint, timestamps in µs, tags)
//        ─▶ Track          (one joint resampled to a uniform 30 Hz, gaps marked)
//        ─▶ RecordedWindow (kWindowFrames frames per tag, or centred in a single take)
//
// Three formats, detected from the content (docs/formats.md describes each exactly):
//   - MSRC-12 `.csv` (+ its `.tagstream` beside it),
//   - the Kinect v2 KinectReader CSV of the Microsoft Labanotation Suite (kinect2-laban),
//   - beckon's own CSV (header `timestamp_us,<JOINT>.x,<JOINT>.y,<JOINT>.z,...[,gesture]`).
//
// Readers throw ReadError for anything they cannot read; whatever they tolerate and skip is
// listed in Recording::warnings. Nothing is skipped silently.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "beckon/config.h"
#include "beckon/descriptor.h"

namespace beckon::host {

// ---------------------------------------------------------------------------------------------
// Joints
// ---------------------------------------------------------------------------------------------

/// Skeleton joints. 0..19 are the Kinect v1 (MSRC-12) order; 20..24 the Kinect v2 extras.
/// Kinect v2 joints 0..19 map onto the same enumerators (SpineBase = kHipCenter, ...).
enum class Joint : std::uint8_t {
  kHipCenter,
  kSpine,
  kShoulderCenter,
  kHead,
  kShoulderLeft,
  kElbowLeft,
  kWristLeft,
  kHandLeft,
  kShoulderRight,
  kElbowRight,
  kWristRight,
  kHandRight,
  kHipLeft,
  kKneeLeft,
  kAnkleLeft,
  kFootLeft,
  kHipRight,
  kKneeRight,
  kAnkleRight,
  kFootRight,
  kSpineShoulder,
  kHandTipLeft,
  kThumbLeft,
  kHandTipRight,
  kThumbRight,
};
inline constexpr std::size_t kJointCount = 25;         ///< every Joint
inline constexpr std::size_t kKinect1JointCount = 20;  ///< MSRC-12 joints: Joint 0..19

/// The canonical upper-case name, e.g. "HAND_RIGHT". O(1).
std::string_view JointName(Joint joint);

/// Parses a joint name case-insensitively, underscores optional: "HAND_LEFT", "hand_left",
/// "HandLeft" and "handleft" are all kHandLeft. nullopt if no joint has that name.
std::optional<Joint> ParseJoint(std::string_view name);

/// Which joint a window follows (docs/algorithm.md §9: one setting for the whole system).
class JointChoice {
 public:
  /// The hand (HAND_LEFT or HAND_RIGHT) whose smoothed path in the window is longer.
  static JointChoice ActiveHand() { return JointChoice(true, Joint::kHandRight); }
  static JointChoice Named(Joint joint) { return JointChoice(false, joint); }
  /// "active-hand" (also "active_hand", "ActiveHand", any case) or a ParseJoint() name.
  /// Throws std::invalid_argument naming what is accepted.
  static JointChoice Parse(std::string_view text);

  bool is_active_hand() const { return active_hand_; }
  /// The named joint. Meaningless for ActiveHand().
  Joint joint() const { return joint_; }
  /// "active-hand" or the canonical joint name; Parse(ToString()) gives the same choice.
  std::string ToString() const;

  friend bool operator==(const JointChoice& a, const JointChoice& b) {
    return a.active_hand_ == b.active_hand_ && (a.active_hand_ || a.joint_ == b.joint_);
  }
  friend bool operator!=(const JointChoice& a, const JointChoice& b) { return !(a == b); }

 private:
  JointChoice(bool active_hand, Joint joint) : active_hand_(active_hand), joint_(joint) {}
  bool active_hand_;
  Joint joint_;
};

// ---------------------------------------------------------------------------------------------
// Recordings
// ---------------------------------------------------------------------------------------------

enum class StreamFormat : std::uint8_t {
  kAuto,       ///< detect from the content (ReadRecording only)
  kMsrc12,     ///< MSRC-12 .csv + .tagstream
  kKinect2,    ///< Kinect v2 KinectReader CSV (kinect2-laban)
  kBeckonCsv,  ///< beckon's own CSV (docs/formats.md)
};

/// "auto", "msrc12", "kinect2", "beckon-csv".
std::string_view StreamFormatName(StreamFormat format);
/// Inverse of StreamFormatName (case-insensitive; "beckon" is accepted too).
std::optional<StreamFormat> ParseStreamFormat(std::string_view name);

/// A position in metres, sensor space: {x, y, z}.
using Point3 = std::array<float, 3>;

/// Readers refuse a coordinate farther than this from the sensor (file, line and field named),
/// as they refuse a non-finite one: depth sensors see a few metres, one 1e30 would dominate
/// the scaling ranges, and the engine refuses such a frame anyway (EngineConfig's default
/// max_abs_coordinate_m, the same 20 m). The writer refuses it too, so what it writes reads back.
inline constexpr float kMaxPlausibleMetres = 20.0F;

/// Something about one line of one file: an error's location, or a warning.
struct Diagnostic {
  std::string file;
  std::size_t line = 0;  ///< 1-based; 0 = the file as a whole (cannot open, empty)
  std::string reason;

  /// "FILE:LINE: reason", or "FILE: reason" when line is 0.
  std::string ToString() const;
};

/// Thrown by the readers. what() is Diagnostic::ToString().
class ReadError : public std::runtime_error {
 public:
  ReadError(std::string file, std::size_t line, std::string reason);

  const std::string& file() const { return where_.file; }
  std::size_t line() const { return where_.line; }
  const std::string& reason() const { return where_.reason; }
  const Diagnostic& diagnostic() const { return where_; }

 private:
  Diagnostic where_;
};

/// One labelled moment (an MSRC-12 action point, or a beckon CSV `gesture` cell).
struct Tag {
  std::int64_t timestamp_us = 0;
  /// The gesture name as written, without the "G<id>" prefix: "Push right", "Beat both".
  std::string gesture;
  /// The MSRC-12 gesture id of a "G<id> <name>" label (3, 6, 11, ...), if there is one.
  std::optional<int> msrc_gesture_id;
  /// 1-based line of Recording::tags_path the tag was read from.
  std::size_t line = 0;
};

/// Every frame of one recorded file. Frame-major storage: index frame * joint_count() + j.
struct Recording {
  std::string path;
  StreamFormat format = StreamFormat::kAuto;
  std::vector<Joint> joints;                ///< the columns present, in file order
  std::vector<std::int64_t> timestamps_us;  ///< strictly increasing
  std::vector<Point3> positions;            ///< metres; frame_count() * joint_count()
  std::vector<std::uint8_t> tracked;        ///< 1 = tracked; same indexing as positions
  std::vector<Tag> tags;                    ///< in file order
  std::string tags_path;                    ///< the file the tags came from ("" if none)
  std::vector<Diagnostic> warnings;         ///< everything tolerated or skipped

  std::size_t frame_count() const { return timestamps_us.size(); }
  std::size_t joint_count() const { return joints.size(); }
  /// True if positions and tracked hold frame_count() * joint_count() entries (the readers
  /// guarantee it; Resample and WriteBeckonCsv check it for hand-made recordings).
  bool IsConsistent() const {
    return positions.size() == timestamps_us.size() * joints.size() && tracked.size() == positions.size();
  }
  /// Column of a joint in this recording, nullopt if absent. O(joint_count()).
  std::optional<std::size_t> JointIndex(Joint joint) const;
  /// Preconditions: frame < frame_count(), joint < joint_count().
  const Point3& position(std::size_t frame, std::size_t joint) const {
    return positions[frame * joints.size() + joint];
  }
  bool is_tracked(std::size_t frame, std::size_t joint) const { return tracked[frame * joints.size() + joint] != 0; }
};

/// The format of a file, from its content: the first non-blank line (after a UTF-8 BOM)
/// starting with `timestamp_us` is beckon CSV, comma separated numbers Kinect v2, whitespace
/// separated numbers MSRC-12. Throws ReadError (cannot open, empty, binary, unknown format).
StreamFormat DetectFormat(const std::string& path);

/// Reads a recording. format = kAuto detects it (DetectFormat); any other value forces that
/// reader. An MSRC-12 file reads its `.tagstream` beside it (same stem); a missing tagstream
/// is a warning (no tags). Throws ReadError on anything it cannot read. Cost: O(file size).
Recording ReadRecording(const std::string& path, StreamFormat format = StreamFormat::kAuto);

/// A tagstream already in memory: the name its diagnostics give it and its text.
struct TagstreamText {
  std::string name;
  std::string_view content;
};

/// ReadRecording on text already in memory (an upload, a live stream's header and rows, a
/// fuzzer's input); `name` names it in diagnostics (`name:line: reason`). Same checks, same
/// errors. An MSRC-12 recording takes its tags from `tagstream`; without one it has no tags
/// (a warning). Nothing touches the file system.
Recording ParseRecording(const std::string& name, std::string_view content, StreamFormat format,
                         const std::optional<TagstreamText>& tagstream = std::nullopt);

/// Writes `recording` as beckon CSV (docs/formats.md): every joint of the recording, untracked
/// joints as 0,0,0, and a `gesture` column when there are tags (each on the row of its
/// nearest frame, written "G<id> <name>" when it has an MSRC-12 id). Throws
/// std::invalid_argument for what the format cannot hold (no frames or joints, a joint twice,
/// an inconsistent recording, a non-finite position, two tags on one frame, a gesture with a
/// comma, a control character other than tab, or surrounding spaces) and std::runtime_error if the file
/// cannot be written.
void WriteBeckonCsv(const Recording& recording, const std::string& path);
/// The text WriteBeckonCsv writes, in memory; `name` names it in the same errors.
std::string BeckonCsvText(const Recording& recording, const std::string& name);

// ---------------------------------------------------------------------------------------------
// Resampling (docs/algorithm.md §9)
// ---------------------------------------------------------------------------------------------

inline constexpr int kResampleRateHz = 30;
/// Longest run of missing frames (at 30 Hz) that resampling interpolates across.
inline constexpr int kMaxGapFrames = 5;
using beckon::kWindowFrames;

/// One joint on a uniform time base: frame k is at t0_us + round(k * 1e6 / rate_hz) µs,
/// whole microseconds like the recorded timestamps (so an exact 30 Hz recording, stamped
/// round(i * 1e6 / 30), resamples onto its own frames).
struct Track {
  Joint joint = Joint::kHandRight;
  std::int64_t t0_us = 0;   ///< first recorded frame of the span (frame 0 is here)
  std::int64_t end_us = 0;  ///< last recorded frame of the span (< one period after the last frame)
  int rate_hz = kResampleRateHz;
  std::vector<Point3> positions;    ///< metres; unspecified where !valid
  std::vector<std::uint8_t> valid;  ///< 0 = in a gap longer than kMaxGapFrames, or outside
                                    ///<     the joint's first..last tracked sample

  std::size_t size() const { return positions.size(); }
  double period_us() const { return 1.0e6 / rate_hz; }
  /// Precondition: k * 2e6 fits in int64 (any k a real recording reaches).
  std::int64_t TimeOfFrame(std::size_t k) const {
    const auto twice = static_cast<std::int64_t>(k) * 2000000;  // round(k * 1e6 / rate), exactly
    return t0_us + (twice + rate_hz) / (2 * static_cast<std::int64_t>(rate_hz));
  }
  /// The frame nearest to t_us; nullopt if the track is empty or t_us lies more than half a
  /// period outside [t0_us, end_us].
  std::optional<std::size_t> NearestFrame(std::int64_t t_us) const;
};

/// Resamples one joint to 30 Hz by linear interpolation on the timestamps. The time base
/// spans the recording's first to last frame in which any joint is tracked (so every joint
/// of a recording shares it). Untracked frames and dropped frames are gaps: with tracked
/// neighbours at ta < tb, the gap is round((tb - ta) / period) - 1 frames; up to
/// kMaxGapFrames it is interpolated, beyond that the frames strictly inside are invalid, as
/// are frames before the joint's first or after its last tracked sample. Throws
/// std::invalid_argument if the recording has no such joint or is not IsConsistent(), or if
/// its tracked span exceeds 24 h (corrupt timestamps). O(frames).
Track Resample(const Recording& recording, Joint joint);

/// `joint` (a Resample of `recording`) relative to the body (DescriptorFrame::kBody): from the
/// hip centre, in torso lengths (core's BodyRelative, as the spotter's windows are). A frame is
/// valid where the joint, HIP_CENTER and SHOULDER_CENTER all are and the torso is at least
/// SpotterConfig's min_torso_m. std::invalid_argument if the recording lacks either body joint.
Track BodyRelativeTrack(const Recording& recording, const Track& joint);

// ---------------------------------------------------------------------------------------------
// Windowing (docs/algorithm.md §9)
// ---------------------------------------------------------------------------------------------

enum class WindowStatus : std::uint8_t {
  kAccepted,
  kNoJoint,          ///< the recording has no such joint (or cannot be resampled)
  kTrackTooShort,    ///< fewer than kWindowFrames resampled frames
  kTagOutsideTrack,  ///< the tag lies outside the span in which the skeleton is tracked
  kGap,              ///< a frame of the window lies in a gap longer than kMaxGapFrames
};
/// "accepted", "no-joint", "track-too-short", "tag-outside-track", "gap".
std::string_view WindowStatusName(WindowStatus status);

/// One candidate sample: kWindowFrames resampled frames of one joint, or why not.
struct RecordedWindow {
  std::string file;                 ///< the recording's path
  std::optional<Tag> tag;           ///< the tag it is centred on; nullopt for a single take
  std::string tags_path;            ///< the file tag->line points into
  double centre_s = 0.0;            ///< requested centre, seconds after the recording's first frame
  Joint joint = Joint::kHandRight;  ///< the joint followed: the named one; for active-hand the
                                    ///< chosen hand (or the hand with the gap when rejected for one)
  std::size_t first_frame = 0;      ///< track frame of window frame 0 (accepted windows)
  std::vector<Point3> frames;       ///< kWindowFrames frames if accepted, else empty
  /// DescriptorKind::kStatistics: the body joints of the same kWindowFrames frames (metres,
  /// sensor space), else empty.
  std::vector<BodyFrame> body;
  WindowStatus status = WindowStatus::kAccepted;
  std::string reason;  ///< why it was rejected; for accepted windows, how it was cut

  bool accepted() const { return status == WindowStatus::kAccepted; }
  /// `TAGS_PATH:LINE: tag "G3 Push right" at 3.072 s: rejected (gap): REASON`, or
  /// `FILE: take centred at 2.850 s: accepted (HAND_LEFT): REASON`.
  std::string Describe() const;
};

/// The six joints of a BodyFrame (hands, shoulders, shoulder and hip centre), each resampled
/// (Resample) on the recording's one time base. Throws as Resample does.
std::vector<Track> BodyTracks(const Recording& recording);
/// Frame k of BodyTracks as a BodyFrame; false when a joint is invalid there.
bool BodyFrameAt(const std::vector<Track>& body, std::size_t k, BodyFrame* out);

/// One window per tag: the kWindowFrames frames with the tag's nearest frame at index
/// kWindowFrames / 2, shifted inward where the track ends. Rejected (with the reason) when
/// the track is shorter than kWindowFrames, the tag lies outside the track, the joint is
/// absent, or a frame of the window is invalid. O(frames + tags * kWindowFrames).
/// With DescriptorFrame::kBody every window's frames are body-relative (BodyRelativeTrack), and a
/// recording without the body joints gives no-joint windows. With DescriptorKind::kStatistics
/// a window also carries the six body joints (RecordedWindow::body), and a gap in any of them
/// rejects it.
std::vector<RecordedWindow> TagWindows(const Recording& recording, const JointChoice& choice,
                                       DescriptorFrame frame = DescriptorFrame::kSensor,
                                       DescriptorKind kind = DescriptorKind::kDynamicInstants);

/// A single take: the kWindowFrames frames centred in the track (first frame
/// (size - kWindowFrames) / 2), with the same rejections as TagWindows.
RecordedWindow TakeWindow(const Recording& recording, const JointChoice& choice,
                          DescriptorFrame frame = DescriptorFrame::kSensor,
                                       DescriptorKind kind = DescriptorKind::kDynamicInstants);

/// The windows a recording yields: MSRC-12 → TagWindows; Kinect v2 → {TakeWindow};
/// beckon CSV → TagWindows if it has tags, else {TakeWindow}.
std::vector<RecordedWindow> CutWindows(const Recording& recording, const JointChoice& choice,
                                       DescriptorFrame frame = DescriptorFrame::kSensor,
                                       DescriptorKind kind = DescriptorKind::kDynamicInstants);

/// Length of the path through `frames` after one [1,4,6,4,1]/16 pass per axis with clamped
/// ends (the active-hand measure). 0 for fewer than two frames. O(frames.size()).
double SmoothedPathLength(const std::vector<Point3>& frames);

}  // namespace beckon::host
