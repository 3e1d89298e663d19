#pragma once
// Live input for the host: a continuous stream of frames (a recording replayed, or beckon-CSV
// lines from a pipe or a loopback socket) -> 30 Hz frames -> the core spotter -> rejection
// -> the engine's decision. The same path serves `beckon spot FILE` and `--stream`, so a file
// and the same file played into a socket are spotted identically.
//
//   LineStream (beckon-CSV text, line by line, malformed lines counted; StreamClock: a frame
//               off the stream's own clock is dropped alone, a header again starts a segment)
//     -> TimedFrame (timestamp, hand, hip centre, shoulder centre, tag)
//     -> Resampler30 (onto t0 + round(k * 1e6 / 30), linear across gaps up to kMaxGapFrames)
//     -> LiveSpotting (PushLive; a due spot is described, rejected or decided)
//
// Evaluation (algorithm.md §3, spotting): a tag is detected when a spotted gesture's decision comes
// within 3 s after it and its window contains it; each spot matches at most one tag.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "beckon/engine.h"
#include "datasets/dataset.h"
#include "formats/live_io.h"
#include "formats/streams.h"
#include "live/stream_clock.h"
#include "beckon/spotter.h"

namespace beckon::host {

/// One sensor frame as the spotter needs it. An absent or untracked joint is all zero.
struct TimedFrame {
  std::int64_t t_us = 0;
  SpotterFrame joints;
  std::optional<Tag> tag;  ///< a label on this frame (beckon-CSV gesture column)
};

/// The frames of a recording, in file order, with the hand `hand` (HIP_CENTER and
/// SHOULDER_CENTER as the spotter's scale; SPINE_SHOULDER stands in for a missing
/// SHOULDER_CENTER, as on a Kinect v2). Throws std::invalid_argument if the recording lacks
/// the hand or the hip centre.
std::vector<TimedFrame> LiveFrames(const Recording& recording, Joint hand);

/// Online 30 Hz resampling of usable frames (all three joints tracked): every grid time after
/// the previous usable frame up to this one is interpolated linearly; a gap of more than
/// kMaxGapFrames missing frames is not bridged (the grid resumes at the next frame).
class Resampler30 {
 public:
  /// max_abs_m: a frame with a coordinate beyond this (metres) is unusable (the engine's bound).
  explicit Resampler30(float max_abs_m = EngineConfig{}.max_abs_coordinate_m) : max_abs_m_(max_abs_m) {}
  /// Appends the grid frames `in` completes to *out (cleared first). Frames at or before the
  /// previous one are ignored (returns false); so are unusable ones (counted).
  bool Push(const TimedFrame& in, std::vector<TimedFrame>* out);
  /// A new segment (a new peer, a header again, a clock that went back): the grid starts at
  /// the next frame; the counts go on.
  void Restart() {
    last_.reset();
    pending_tag_.reset();
  }
  std::size_t gaps() const { return gaps_; }
  /// Frames with an untracked, non-finite or out-of-range joint.
  std::size_t unusable() const { return unusable_; }

 private:
  float max_abs_m_;
  std::size_t unusable_ = 0;
  std::optional<TimedFrame> last_;
  std::optional<Tag> pending_tag_;
  std::int64_t t0_us_ = 0;
  std::int64_t next_k_ = 0;
  std::size_t gaps_ = 0;
};

/// What a line of a stream (or its end) gives on: frames in stream order, and where a new
/// segment starts among them (the resampler and the spotter start again there).
struct StreamFrames {
  std::vector<TimedFrame> frames;
  /// A new segment starts before frames[i] (i == frames.size(): after all of them).
  std::optional<std::size_t> new_segment_at;
  /// What happened to the stream's clock or segment, in words ("" if nothing): a clock that
  /// moved, a header again.
  std::string note;
};

/// A beckon-CSV stream read line by line: the first non-blank line is the header; every
/// other line is one frame or a counted, reported error. Nothing a line holds can throw
/// out of Feed. The frames follow the stream's own clock (StreamClock): a frame far ahead or
/// far behind it is dropped alone, a repeated or earlier timestamp too, and a clock that
/// really moved is followed from the next frame on. A header line again inside the stream
/// (`beckon play` sends one before each file) starts a new segment.
class LineStream {
 public:
  explicit LineStream(std::string name, Joint hand) : name_(std::move(name)), hand_(hand) {}
  /// One line without its line end. Returns the frames it lets through: none, the frame it
  /// held, or (when it confirms a frame held back as off the clock) that one and its own.
  StreamFrames Feed(const std::string& line);
  /// The end of the stream or of a peer's connection: a frame still held back is passed on
  /// if it lies ahead of the clock, dropped (and counted) otherwise.
  StreamFrames Finish();
  /// A line longer than this is refused unread (kMaxLineBytes), and counted.
  static constexpr std::size_t kMaxLineBytes = 64 * 1024;

  bool has_header() const { return !header_.empty(); }
  std::size_t lines() const { return line_; }
  /// Frames passed on.
  std::size_t frames() const { return frames_; }
  /// Every error: lines that held no frame, and frames dropped for their timestamp.
  std::size_t malformed() const { return malformed_; }
  /// Of the errors, the frames dropped for their timestamp (off the stream's clock).
  std::size_t off_clock() const { return off_clock_; }
  /// Times the stream's clock moved (ahead or back) and was followed.
  std::uint64_t clock_jumps() const { return clock_.jumps(); }
  /// New segments inside a connection: a header again, or a clock that went back.
  std::size_t segments() const { return segments_; }
  /// The last kKeptErrors errors, "NAME:LINE: reason" (malformed() counts them all).
  const std::vector<std::string>& errors() const { return errors_; }
  static constexpr std::size_t kKeptErrors = 20;
  /// Records an error not tied to a line's content, with the number of the last line fed.
  void Report(const std::string& reason) { Report(line_, reason); }
  /// Records an error of line `line`.
  void Report(std::size_t line, const std::string& reason);
  /// A line that was not fed (too long, or cut off by the end of the stream) counts as a line:
  /// the error carries its own number, and the lines after it keep theirs.
  void SkipLine(const std::string& reason) {
    ++line_;
    Report(reason);
  }
  /// A new peer: it sends a header again. The counts go on.
  void Restart() {
    header_.clear();
    clock_.Reset();
    held_.reset();
  }

 private:
  bool AcceptHeader(const std::string& text);
  void Take(TimedFrame frame, StreamFrames* out);

  std::string name_;
  Joint hand_;
  std::string header_;
  std::size_t line_ = 0;
  std::size_t frames_ = 0;
  std::size_t malformed_ = 0;
  std::size_t off_clock_ = 0;
  std::size_t segments_ = 0;
  StreamClock clock_;
  std::size_t clock_line_ = 0;      ///< the line of the last frame passed on
  std::optional<TimedFrame> held_;  ///< the frame the clock holds back
  std::size_t held_line_ = 0;
  std::vector<std::string> errors_;
};

struct RejectOptions {
  bool enabled = true;
  /// How the pretraining distances are measured: leave-one-person-out (each training person's
  /// windows against a GNG pretrained on the other people's, so the threshold measures how far
  /// a person the network never saw sits; needs two people or more in the data, else
  /// `training`), or `training` (the windows against the GNG pretrained on all of them, issue 10).
  bool leave_one_out = true;
  /// Threshold = this quantile of the pretraining windows' nearest-node distances ...
  double quantile = 1.0;
  /// ... times this.
  double scale = 1.0;
};

/// One spotted gesture and what was done about it.
struct SpotEvent {
  Spot spot;
  double start_s = 0.0;     ///< segment start, seconds on the stream's clock
  double centre_s = 0.0;    ///< window centre
  double decision_s = 0.0;  ///< when the window was complete and the decision taken
  double window_first_s = 0.0;  ///< the window's first frame (its last is at decision_s)
  double distance = -1.0;   ///< nearest-node distance (scaled descriptor units)
  bool accepted = false;    ///< false: unknown, the robot does not move
  NodeIndex node = kNoNode;
  Decision decision{};      ///< meaningful when accepted
  Status status = Status::kOk;  ///< the engine's answer (kOk, or why nothing was decided)
};

/// The engine, the spotter and rejection over one stream. The caller owns the engine;
/// LiveSpotting never learns: a decision is pending in the engine until the caller rewards it
/// (or the next one replaces it). With `reject`, a spot is unknown when the engine's
/// rejection threshold (Engine::rejection_threshold, kept in the model image) says so; an
/// engine without one rejects nothing.
class LiveSpotting {
 public:
  LiveSpotting(GngEngine& engine, const SpotterConfig& config, bool reject);
  /// A new stream: the spotter forgets (the engine's window fills again).
  void Reset(const SpotterConfig& config);
  /// One 30 Hz frame. Returns the spot it completed, if any.
  std::optional<SpotEvent> Push(const TimedFrame& frame);
  /// Frames the engine or spotter refused (untracked, out of range), by status name.
  std::size_t refused() const { return refused_; }
  /// The threshold spots are judged by; -1 when nothing is rejected.
  float threshold() const { return reject_ && engine_.has_rejection_threshold() ? engine_.rejection_threshold() : -1.0F; }
  const Spotter& spotter() const { return spotter_; }

 private:
  GngEngine& engine_;
  Spotter spotter_;
  bool reject_;
  std::vector<std::int64_t> times_;  // time of every accepted frame, by spotter frame number
  std::size_t refused_ = 0;
};

/// Pretrains `engine` (already Init'ed) on the dataset's samples, `epochs` shuffled passes,
/// then sets the engine's rejection threshold from their nearest-node distances
/// (RejectionThresholdFor; with reject.leave_one_out, LeaveOneOutThreshold) and returns it.
float PretrainForSpotting(GngEngine& engine, const Dataset& data, int epochs, std::uint64_t seed,
                          const RejectOptions& reject);

/// The threshold from leave-one-person-out distances: for each person of `data` (MSRC-12's
/// _pNN of the sample's file), an engine like `engine` (its config and seed) pretrained on the
/// others' samples; reject.quantile of all held-out distances, times reject.scale. nullopt
/// when the data holds fewer than two people.
std::optional<float> LeaveOneOutThreshold(const GngEngine& engine, const Dataset& data, int epochs, std::uint64_t seed,
                                          const RejectOptions& reject);

/// The rejection threshold for `engine` as it is now: reject.quantile of the dataset's
/// nearest-node distances, times reject.scale. Throws std::invalid_argument if it cannot.
float RejectionThresholdFor(const GngEngine& engine, const Dataset& data, const RejectOptions& reject);

/// The engine's own threshold if it has one (a model image keeps it); otherwise derives it
/// from `data` (RejectionThresholdFor), sets it on the engine and returns it.
float EnsureRejectionThreshold(GngEngine& engine, const Dataset& data, const RejectOptions& reject);

/// What a live stream's reader tells its user (spot --stream, teach --stream). Every hook is
/// optional.
struct StreamHooks {
  /// A frame as read (`read`: tags, the trail) and the 30 Hz frames it completed.
  std::function<void(const TimedFrame& read, const std::vector<TimedFrame>& grid)> frame;
  /// A (new) peer connected, or a new segment began inside the stream (a header again, a clock
  /// that went back): the spotter forgets (LiveSpotting::Reset).
  std::function<void()> connected;
  /// After every event: what happened in words ("" for an ordinary line), with the counts.
  std::function<void(const std::string& what, const LineStream& lines, const Resampler30& resampler)> status;
  /// Checked after every event (a source reports a stall every stall time): true ends the loop.
  std::function<bool()> stop;
};

/// The read loop of a live stream: lines -> frames (on the stream's clock) -> 30 Hz frames,
/// malformed lines, stalls and disconnects counted and reported on stderr: the first 20 errors
/// as they come, then at every stall, disconnect and at the end how many more there were
/// ("...and 256 more errors not shown (276 in all; the last: ...)"). A TCP source waits for the
/// next peer after a disconnect (an idle peer let go counts as one), until `connections` peers
/// have gone (0: forever); stdin ends the loop at its end. `lines` and `resampler` hold the
/// counts afterwards.
void RunStream(LineSource& source, bool tcp, int stall_ms, int connections, LineStream& lines, Resampler30& resampler,
               const StreamHooks& hooks);

/// One tag of an evaluated stream.
struct EvalTag {
  std::string file;
  std::int64_t t_us = 0;
  std::string label;
  bool in_vocabulary = false;
};

/// The tag a spot belongs to: of the tags of its file inside its window
/// [window_first_us, decision_us] that its decision follows by at most 3 s, the nearest to
/// its centre. nullopt if none.
std::optional<std::size_t> TagForSpot(const std::vector<EvalTag>& tags, const std::string& file,
                                      std::int64_t window_first_us, std::int64_t centre_us, std::int64_t decision_us);

/// Pretraining windows aligned the way the spotter aligns them: the spotter runs over each
/// recording, and every spot that belongs to a tag the gesture map knows yields its window
/// (centred on the movement's peak, not on the tag), in options.descriptor.frame (PushLive).
/// Scaled with ranges over these windows.
/// Throws std::runtime_error if none.
Dataset SpottedDataset(const std::string& name, const std::vector<std::string>& files, const DatasetOptions& options,
                       const SpotterConfig& spotter, Joint hand);

struct EvalSpot {
  std::string file;
  std::int64_t decision_us = 0;
  std::int64_t window_first_us = 0;  ///< the window's first and last frame times
  std::int64_t window_last_us = 0;
  bool accepted = false;
};

struct SpotScore {
  std::size_t tags = 0, in_vocabulary = 0, out_of_vocabulary = 0, spotted = 0, matched = 0;
  double precision = 0.0, recall = 0.0, f1 = 0.0, latency_median_s = 0.0;
  double latency_p90_s = 0.0;               ///< nearest-rank 90th percentile of the same latencies
  double recall_in_vocabulary = 0.0;        ///< share of vocabulary tags matched by any spot
  double accepted_in_vocabulary = 0.0;      ///< share of vocabulary tags matched by an accepted spot
  double rejected_out_of_vocabulary = 0.0;  ///< share of other tags no accepted spot matches
  /// What moves the robot: F1 of the accepted spots against the vocabulary tags (a vocabulary
  /// tag counts only when its spot is accepted; every other accepted spot, whether it matched
  /// an out-of-vocabulary tag or none, is a false alarm).
  std::size_t accepted = 0;  ///< accepted spots
  double accepted_precision = 0.0, accepted_recall = 0.0, accepted_f1 = 0.0;
};

/// Matches spots to tags (per file, each tag in time order takes the earliest free spot that
/// qualifies) and scores them. Precision and recall count every tag (the spotter does not
/// know the vocabulary); latency is decision time minus tag time over matched tags.
SpotScore Evaluate(const std::vector<EvalTag>& tags, const std::vector<EvalSpot>& spots);
/// Evaluate over one file's tags and spots.
SpotScore EvaluateFile(const std::vector<EvalTag>& tags, const std::vector<EvalSpot>& spots, const std::string& file);

}  // namespace beckon::host
