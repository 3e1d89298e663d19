#include "live/live.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace beckon::host {

namespace {
constexpr std::int64_t kMatchWindowUs = 3000000;  // algorithm.md §3, spotting: within 3 s after the tag
constexpr std::size_t kKeptErrors = 20;

Vec3 JointAt(const Recording& rec, std::size_t frame, const std::optional<std::size_t>& column) {
  if (!column || !rec.is_tracked(frame, *column)) return Vec3::Zero();
  const Point3& p = rec.position(frame, *column);
  return Vec3(p[0], p[1], p[2]);
}

// All three joints tracked, finite and within bound (an absurd value must not reach the
// interpolation, where it would swamp its neighbours).
bool Usable(const SpotterFrame& f, float bound) {
  auto ok = [bound](const Vec3& p) {
    if (p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F) return false;
    for (int i = 0; i < 3; ++i) {
      if (!(std::fabs(p[i]) <= bound)) return false;
    }
    return true;
  };
  return ok(f.hand) && ok(f.hip_centre) && ok(f.shoulder_centre);
}

Vec3 Lerp(const Vec3& a, const Vec3& b, float t) { return (1.0F - t) * a + t * b; }  // exact at t = 0 and 1
bool Untracked(const Vec3& p) { return p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F; }
// An optional joint: interpolated where both ends track it, else untracked (zero).
Vec3 LerpJoint(const Vec3& a, const Vec3& b, float t) { return Untracked(a) || Untracked(b) ? Vec3::Zero() : Lerp(a, b, t); }
// An optional joint must be plausible where tracked (an absurd value must not reach the
// interpolation either); untracked, it is zero.
Vec3 Plausible(const Vec3& p, float bound) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::fabs(p[i]) <= bound)) return Vec3::Zero();
  }
  return p;
}

std::int64_t GridTime(std::int64_t t0, std::int64_t k) {
  return t0 + (k * 2000000 + kResampleRateHz) / (2 * kResampleRateHz);  // as Track::TimeOfFrame
}
}  // namespace

std::vector<TimedFrame> LiveFrames(const Recording& recording, Joint hand) {
  const std::optional<std::size_t> h = recording.JointIndex(hand);
  const std::optional<std::size_t> hip = recording.JointIndex(Joint::kHipCenter);
  std::optional<std::size_t> shoulder = recording.JointIndex(Joint::kShoulderCenter);
  if (!shoulder) shoulder = recording.JointIndex(Joint::kSpineShoulder);
  if (!h || !hip || !shoulder) {
    throw std::invalid_argument(recording.path + ": spotting needs " + std::string(JointName(hand)) +
                                ", HIP_CENTER and SHOULDER_CENTER (or SPINE_SHOULDER)");
  }
  // Both hands and both shoulders when the recording has them (the person spotter and the
  // statistics descriptor read them); absent, they stay untracked.
  const std::optional<std::size_t> hl = recording.JointIndex(Joint::kHandLeft);
  const std::optional<std::size_t> hr = recording.JointIndex(Joint::kHandRight);
  const std::optional<std::size_t> sl = recording.JointIndex(Joint::kShoulderLeft);
  const std::optional<std::size_t> sr = recording.JointIndex(Joint::kShoulderRight);
  std::vector<TimedFrame> frames(recording.frame_count());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].t_us = recording.timestamps_us[k];
    SpotterFrame& f = frames[k].joints;
    f.hand = JointAt(recording, k, h);
    f.hip_centre = JointAt(recording, k, hip);
    f.shoulder_centre = JointAt(recording, k, shoulder);
    f.hand_left = JointAt(recording, k, hl);
    f.hand_right = JointAt(recording, k, hr);
    f.shoulder_left = JointAt(recording, k, sl);
    f.shoulder_right = JointAt(recording, k, sr);
  }
  for (const Tag& tag : recording.tags) {  // on the nearest frame, like a beckon-CSV cell
    auto it = std::lower_bound(recording.timestamps_us.begin(), recording.timestamps_us.end(), tag.timestamp_us);
    std::size_t k = static_cast<std::size_t>(it - recording.timestamps_us.begin());
    if (k == frames.size() || (k > 0 && tag.timestamp_us - frames[k - 1].t_us <= frames[k].t_us - tag.timestamp_us)) {
      if (k == 0) continue;
      --k;
    }
    frames[k].tag = tag;
  }
  return frames;
}

bool Resampler30::Push(const TimedFrame& in_frame, std::vector<TimedFrame>* out) {
  out->clear();
  if (!Usable(in_frame.joints, max_abs_m_)) {
    ++unusable_;
    return false;
  }
  TimedFrame in = in_frame;
  for (Vec3* j : {&in.joints.hand_left, &in.joints.hand_right, &in.joints.shoulder_left, &in.joints.shoulder_right}) {
    *j = Plausible(*j, max_abs_m_);
  }
  if (last_ && in.t_us <= last_->t_us) return false;
  if (!last_) {
    t0_us_ = in.t_us;
    next_k_ = 1;
    last_ = in;
    out->push_back(in);
    return true;
  }
  const double period = 1.0e6 / kResampleRateHz;
  const auto missing = static_cast<std::int64_t>(std::llround(static_cast<double>(in.t_us - last_->t_us) / period)) - 1;
  if (missing > kMaxGapFrames) {  // not bridged: the grid restarts here
    ++gaps_;
    t0_us_ = in.t_us;
    next_k_ = 1;
    last_ = in;
    out->push_back(in);
    return true;
  }
  for (;; ++next_k_) {
    const std::int64_t t = GridTime(t0_us_, next_k_);
    if (t > in.t_us) break;
    const float a = static_cast<float>(static_cast<double>(t - last_->t_us) / static_cast<double>(in.t_us - last_->t_us));
    TimedFrame f;
    f.t_us = t;
    const SpotterFrame& p = last_->joints;
    const SpotterFrame& q = in.joints;
    f.joints.hand = Lerp(p.hand, q.hand, a);
    f.joints.hip_centre = Lerp(p.hip_centre, q.hip_centre, a);
    f.joints.shoulder_centre = Lerp(p.shoulder_centre, q.shoulder_centre, a);
    f.joints.hand_left = LerpJoint(p.hand_left, q.hand_left, a);
    f.joints.hand_right = LerpJoint(p.hand_right, q.hand_right, a);
    f.joints.shoulder_left = LerpJoint(p.shoulder_left, q.shoulder_left, a);
    f.joints.shoulder_right = LerpJoint(p.shoulder_right, q.shoulder_right, a);
    out->push_back(f);
  }
  // A tag rides on the next grid frame (evaluation uses the tag's own time).
  if (in.tag) pending_tag_ = in.tag;
  if (pending_tag_ && !out->empty()) {
    out->front().tag = pending_tag_;
    pending_tag_.reset();
  }
  last_ = in;
  return true;
}

void LineStream::Report(std::size_t line, const std::string& reason) {
  ++malformed_;
  if (errors_.size() >= kKeptErrors) errors_.erase(errors_.begin());
  errors_.push_back(name_ + ":" + std::to_string(line) + ": " + reason);
}

namespace {
// "10.000 s after", "0.400 s before": how far `t` lies from the clock's `from`.
std::string HowFar(std::int64_t t, std::int64_t from) {
  const double s = (static_cast<double>(t) - static_cast<double>(from)) / 1e6;
  char text[64];
  std::snprintf(text, sizeof text, "%.3f s %s", std::fabs(s), s >= 0.0 ? "after" : "before");
  return text;
}

bool IsHeaderLine(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t");
  return first != std::string::npos && text.compare(first, 12, "timestamp_us") == 0 &&
         (text.size() == first + 12 || text[first + 12] == ',' || text[first + 12] == ' ' || text[first + 12] == '\t');
}
}  // namespace

bool LineStream::AcceptHeader(const std::string& text) {
  try {  // a header alone is no recording; check it with one dummy row of zeros
    const std::size_t cells = static_cast<std::size_t>(std::count(text.begin(), text.end(), ','));
    std::string row = "0";
    for (std::size_t c = 0; c < cells; ++c) row += ",0";
    if (text.size() >= 8 && text.compare(text.size() - 8, 8, ",gesture") == 0) row.pop_back();
    (void)ParseRecording(name_, text + "\n" + row + "\n", StreamFormat::kBeckonCsv);
    header_ = text;
    return true;
  } catch (const std::exception& e) {
    Report(std::string("not a beckon-CSV header (docs/formats.md): ") + e.what());
    return false;
  }
}

void LineStream::Take(TimedFrame frame, StreamFrames* out) {
  out->frames.push_back(std::move(frame));
  ++frames_;
}

StreamFrames LineStream::Finish() {
  StreamFrames out;
  if (!held_) return out;
  const std::int64_t held_t = held_->t_us;
  const std::int64_t clock_t = clock_.last().value_or(held_t);
  if (clock_.Flush()) {  // ahead: nothing came to refute it
    Take(std::move(*held_), &out);
    clock_line_ = held_line_;
  } else {
    ++off_clock_;
    Report(held_line_, "timestamp " + std::to_string(held_t) + " us lies " + HowFar(held_t, clock_t) +
                           " the stream's clock (line " + std::to_string(clock_line_) +
                           ") and the stream ended before a frame followed it: dropped");
  }
  held_.reset();
  return out;
}

StreamFrames LineStream::Feed(const std::string& line) {
  StreamFrames out;
  ++line_;
  if (line.size() > kMaxLineBytes) {
    Report("line of " + std::to_string(line.size()) + " bytes refused (at most " + std::to_string(kMaxLineBytes) + ")");
    return out;
  }
  std::string text = line;
  if (!text.empty() && text.back() == '\r') text.pop_back();
  if (text.find_first_not_of(" \t") == std::string::npos) return out;  // blank
  if (header_.empty()) {
    (void)AcceptHeader(text);
    return out;
  }
  if (IsHeaderLine(text)) {  // a header again: a new segment (beckon play sends one per file)
    if (!AcceptHeader(text)) return out;  // reported; the rows go on under the old header
    out = Finish();
    clock_.Reset();
    ++segments_;
    out.new_segment_at = out.frames.size();
    out.note = "line " + std::to_string(line_) + ": a header again: a new segment (the spotter starts again)";
    return out;
  }
  try {
    const Recording rec = ParseRecording(name_, header_ + "\n" + text + "\n", StreamFormat::kBeckonCsv);
    const std::int64_t t = rec.timestamps_us.front();
    std::vector<TimedFrame> frames = LiveFrames(rec, hand_);
    const std::optional<std::int64_t> clock_t = clock_.last();
    const StreamClock::Step step = clock_.Push(t);
    if (step.drop_held) {  // the frame held back was off the clock: it alone is lost
      ++off_clock_;
      Report(held_line_, "timestamp " + std::to_string(held_->t_us) + " us lies " + HowFar(held_->t_us, *clock_t) +
                             " the stream's clock (line " + std::to_string(clock_line_) +
                             ") and the next frame did not follow it: dropped");
      held_.reset();
    }
    if (step.pass_held) {  // the stream's clock moved there: follow it
      if (step.went_back) out.new_segment_at = 0;
      out.note = "line " + std::to_string(held_line_) + ": the stream's clock moved " + HowFar(held_->t_us, *clock_t) +
                 " the previous frame (line " + std::to_string(clock_line_) + ") and the next frame followed it" +
                 (step.went_back ? ": a new segment (the spotter starts again)" : "");
      if (step.went_back) ++segments_;
      Take(std::move(*held_), &out);
      held_.reset();
    }
    if (step.drop) {
      ++off_clock_;
      Report("timestamp " + std::to_string(t) + " us does not increase (previous " + std::to_string(*clock_t) + " us, line " +
             std::to_string(clock_line_) + ")");
    } else if (step.hold) {
      held_ = std::move(frames.front());
      held_line_ = line_;
    } else {
      Take(std::move(frames.front()), &out);
      clock_line_ = line_;
    }
  } catch (const ReadError& e) {
    Report(e.reason());
  } catch (const std::exception& e) {
    Report(e.what());
  }
  return out;
}

LiveSpotting::LiveSpotting(GngEngine& engine, const SpotterConfig& config, bool reject)
    : engine_(engine), reject_(reject) {
  Reset(config);
}

void LiveSpotting::Reset(const SpotterConfig& config) {
  if (spotter_.Init(config) != Status::kOk) throw std::invalid_argument("invalid spotter configuration");
  times_.clear();
}

std::optional<SpotEvent> LiveSpotting::Push(const TimedFrame& frame) {
  Spot spot;
  bool due = false;
  if (PushLive(engine_, spotter_, frame.joints, &spot, &due) != Status::kOk) {
    ++refused_;
    return std::nullopt;
  }
  times_.push_back(frame.t_us);
  if (!due) return std::nullopt;
  SpotEvent e;
  e.spot = spot;
  const bool follow = spotter_.config().mode == SpotMode::kFollow;
  e.start_s = static_cast<double>(times_[spot.first]) / 1e6;
  e.centre_s = static_cast<double>(times_[spot.centre]) / 1e6;
  e.decision_s = static_cast<double>(frame.t_us) / 1e6;
  // What the decision describes: the segment (kFollow), or the window centred on its peak.
  e.window_first_s = static_cast<double>(times_[follow ? spot.first : spot.due + 1U - kWindowFrames]) / 1e6;
  Descriptor xi;
  e.status = follow ? engine_.DescribeLast(SpotFrames(spot), &xi) : engine_.Describe(&xi);
  if (e.status != Status::kOk) return e;
  const float d_sq = NearestDistanceSq(engine_.model(), xi);
  e.distance = d_sq < 0.0F ? -1.0 : std::sqrt(static_cast<double>(d_sq));
  if (threshold() >= 0.0F && IsUnknown(engine_.model(), xi, threshold())) return e;  // unknown: nothing moves
  e.status = engine_.DecideOn(xi, &e.decision);
  e.accepted = e.status == Status::kOk;
  e.node = e.decision.node;
  return e;
}

namespace {
// Pretrains on the samples whose index `keep` accepts, `epochs` shuffled passes.
template <class Keep>
void PretrainOn(GngEngine& engine, const Dataset& data, int epochs, std::uint64_t seed, Keep keep) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    if (keep(i)) order.push_back(i);
  }
  Rng data_rng(seed, 0x59A7);
  for (int e = 0; e < epochs; ++e) {
    Shuffle(order, data_rng);
    for (std::size_t i : order) {
      if (engine.Pretrain(data.samples[i].scaled) != Status::kOk) {
        throw std::runtime_error(data.samples[i].origin + ": pretraining refused the window");
      }
    }
  }
}

// "P1_1_3_p06.csv spot at 3.2 s" -> "p06"; "" when the name carries no person.
std::string PersonOfOrigin(const std::string& origin) {
  const std::string file = origin.substr(0, origin.find(' '));
  std::string stem = file.substr(file.find_last_of('/') + 1);
  stem = stem.substr(0, stem.rfind('.'));
  const std::size_t at = stem.rfind("_p");
  return at == std::string::npos ? std::string() : stem.substr(at + 1);
}
}  // namespace

std::optional<float> LeaveOneOutThreshold(const GngEngine& engine, const Dataset& data, int epochs, std::uint64_t seed,
                                          const RejectOptions& reject) {
  std::vector<std::string> person(data.samples.size());
  std::vector<std::string> people;
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    person[i] = PersonOfOrigin(data.samples[i].origin);
    if (std::find(people.begin(), people.end(), person[i]) == people.end()) people.push_back(person[i]);
  }
  if (people.size() < 2) return std::nullopt;
  std::vector<float> d_sq;
  auto held = std::make_unique<GngEngine>();
  for (const std::string& p : people) {
    if (held->Init(engine.config(), seed) != Status::kOk) throw std::runtime_error("invalid engine configuration");
    PretrainOn(*held, data, epochs, seed, [&](std::size_t i) { return person[i] != p; });
    for (std::size_t i = 0; i < data.samples.size(); ++i) {
      if (person[i] == p) d_sq.push_back(std::max(0.0F, NearestDistanceSq(held->model(), data.samples[i].scaled)));
    }
  }
  float threshold = 0.0F;
  if (RejectionThreshold(d_sq.data(), d_sq.size(), static_cast<float>(reject.quantile), static_cast<float>(reject.scale),
                         &threshold) != Status::kOk) {
    throw std::invalid_argument("cannot derive a rejection threshold (quantile in (0, 1], scale in (0, 100])");
  }
  return threshold;
}

float PretrainForSpotting(GngEngine& engine, const Dataset& data, int epochs, std::uint64_t seed,
                          const RejectOptions& reject) {
  std::optional<float> loo;
  if (reject.leave_one_out) loo = LeaveOneOutThreshold(engine, data, epochs, seed, reject);  // before: engine is fresh
  PretrainOn(engine, data, epochs, seed, [](std::size_t) { return true; });
  const float threshold = loo ? *loo : RejectionThresholdFor(engine, data, reject);
  if (engine.SetRejectionThreshold(threshold) != Status::kOk) throw std::runtime_error("the rejection threshold is out of range");
  return threshold;
}

float EnsureRejectionThreshold(GngEngine& engine, const Dataset& data, const RejectOptions& reject) {
  if (engine.has_rejection_threshold()) return engine.rejection_threshold();
  const float threshold = RejectionThresholdFor(engine, data, reject);
  if (engine.SetRejectionThreshold(threshold) != Status::kOk) throw std::runtime_error("the rejection threshold is out of range");
  return threshold;
}

float RejectionThresholdFor(const GngEngine& engine, const Dataset& data, const RejectOptions& reject) {
  std::vector<float> d_sq;
  for (const Sample& s : data.samples) d_sq.push_back(std::max(0.0F, NearestDistanceSq(engine.model(), s.scaled)));
  float threshold = 0.0F;
  if (d_sq.empty() || RejectionThreshold(d_sq.data(), d_sq.size(), static_cast<float>(reject.quantile),
                                         static_cast<float>(reject.scale), &threshold) != Status::kOk) {
    throw std::invalid_argument("cannot derive a rejection threshold (quantile in (0, 1], scale in (0, 100])");
  }
  return threshold;
}

namespace {
// The errors of a stream on stderr: the first kPrintedErrors as they come, then only counted;
// the count of those not shown is said at every stall, disconnect and at the end.
class ErrorLines {
 public:
  static constexpr std::size_t kPrintedErrors = 20;
  void Print(const LineStream& lines) {
    const std::size_t fresh = lines.malformed() - seen_;
    const std::vector<std::string>& kept = lines.errors();
    for (std::size_t i = fresh > kept.size() ? fresh - kept.size() : 0; i < fresh; ++i) {
      if (printed_ < kPrintedErrors) {
        std::fprintf(stderr, "malformed: %s\n", kept[kept.size() - fresh + i].c_str());
        ++printed_;
      }
    }
    seen_ = lines.malformed();
  }
  /// "...and 256 more errors (276 in all; the last: ...)", when there are new ones not shown.
  void Summarise(const LineStream& lines) {
    Print(lines);
    const std::size_t hidden = seen_ - printed_;
    if (hidden == said_) return;
    said_ = hidden;
    std::fprintf(stderr, "malformed: ...and %zu more error%s not shown (%zu in all; the last: %s)\n", hidden,
                 hidden == 1 ? "" : "s", seen_, lines.errors().empty() ? "?" : lines.errors().back().c_str());
  }

 private:
  std::size_t seen_ = 0;
  std::size_t printed_ = 0;
  std::size_t said_ = 0;
};
}  // namespace

void RunStream(LineSource& source, bool tcp, int stall_ms, int connections, LineStream& lines, Resampler30& resampler,
               const StreamHooks& hooks) {
  std::string line;
  std::vector<TimedFrame> grid;
  ErrorLines errors;
  std::size_t disconnects = 0;
  // Frames on, a new segment where the stream starts one.
  const auto give = [&](const StreamFrames& fed) {
    if (!fed.note.empty()) std::fprintf(stderr, "stream: %s\n", fed.note.c_str());
    for (std::size_t i = 0; i <= fed.frames.size(); ++i) {
      if (fed.new_segment_at == i) {
        resampler.Restart();
        if (hooks.connected) hooks.connected();
      }
      if (i == fed.frames.size()) break;
      if (!resampler.Push(fed.frames[i], &grid)) grid.clear();
      if (hooks.frame) hooks.frame(fed.frames[i], grid);
    }
  };
  // A peer gone (or stdin's end): its partial line counted, a frame still held decided.
  const auto gone = [&]() {
    if (source.partial_bytes() > 0) {
      lines.SkipLine(source.partial_too_long()
                         ? "line longer than " + std::to_string(LineStream::kMaxLineBytes) +
                               " bytes refused, cut off by the end of the stream (" +
                               std::to_string(source.partial_bytes()) + " bytes dropped)"
                         : "stream closed mid-line (" + std::to_string(source.partial_bytes()) + " bytes dropped)");
    }
    give(lines.Finish());
    ++disconnects;
    return !tcp || (connections > 0 && disconnects >= static_cast<std::size_t>(connections));
  };
  for (bool done = false; !done;) {
    std::string what;
    switch (source.Next(&line)) {
      case LineSource::Event::kLine:
        give(lines.Feed(line));
        break;
      case LineSource::Event::kTooLong:
        what = "line longer than " + std::to_string(LineStream::kMaxLineBytes) + " bytes refused";
        lines.SkipLine(what);
        break;
      case LineSource::Event::kStall:
        what = "nothing for " + std::to_string(stall_ms) + " ms (stalled; still waiting)";
        break;
      case LineSource::Event::kDisconnected:
        done = gone();
        what = tcp ? "disconnected; waiting for a reconnect" : "disconnected";
        break;
      case LineSource::Event::kIdle: {
        done = gone();
        char idle[32];
        std::snprintf(idle, sizeof idle, "%g", static_cast<double>(source.idle().count()) / 1e3);
        what = std::string("disconnected: no line for ") + idle + " s (--idle-s); the slot is free, waiting for the next peer";
        break;
      }
      case LineSource::Event::kConnected:
        what = "connected";
        lines.Restart();  // a new peer sends a new header
        resampler.Restart();
        if (hooks.connected) hooks.connected();
        break;
      case LineSource::Event::kEnd:
        give(lines.Finish());
        what = "ended";
        done = true;
        break;
    }
    if (!what.empty()) std::fprintf(stderr, "stream: %s\n", what.c_str());
    if (what.empty() || what == "connected") {
      errors.Print(lines);
    } else {
      errors.Summarise(lines);
    }
    if (hooks.status) hooks.status(what, lines, resampler);
    if (hooks.stop && hooks.stop()) done = true;
  }
  errors.Summarise(lines);
}

std::optional<std::size_t> TagForSpot(const std::vector<EvalTag>& tags, const std::string& file,
                                      std::int64_t window_first_us, std::int64_t centre_us, std::int64_t decision_us) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const EvalTag& t = tags[i];
    if (t.file != file || t.t_us < window_first_us || t.t_us > decision_us || decision_us - t.t_us > kMatchWindowUs) continue;
    if (!best || std::llabs(t.t_us - centre_us) < std::llabs(tags[*best].t_us - centre_us)) best = i;
  }
  return best;
}

Dataset SpottedDataset(const std::string& name, const std::vector<std::string>& files, const DatasetOptions& options,
                       const SpotterConfig& spotter_config, Joint hand) {
  Dataset d;
  d.name = name;
  d.descriptor = options.descriptor;
  auto engine = std::make_unique<GngEngine>();  // only its window: the spotter's frames
  EngineConfig window_config;
  window_config.descriptor = options.descriptor;  // what PushLive puts in the window, and how it is described
  for (float& scale : window_config.descriptor.features.scale) scale = 1.0F;  // raw descriptors only
  const bool follow = spotter_config.mode == SpotMode::kFollow;
  // Why nothing was usable, said in the error (issue 24: it named no reason).
  std::size_t unreadable = 0;
  std::string first_unreadable;
  std::size_t vocabulary_tags = 0;
  std::size_t usable_frames = 0;
  for (const std::string& file : files) {
    std::string reason;
    const std::optional<Recording> read = ReadOrSkip(file, options.format, &d.skipped, &reason);
    if (!read) {
      if (unreadable++ == 0) first_unreadable = reason;
      continue;
    }
    const Recording& rec = *read;
    std::vector<EvalTag> tags;  // the vocabulary's only
    std::vector<Gesture> gesture;
    for (const Tag& t : rec.tags) {
      if (auto g = options.gestures.ClassifyTag(t)) {
        tags.push_back({file, t.timestamp_us, t.gesture, true});
        gesture.push_back(*g);
      }
    }
    vocabulary_tags += tags.size();
    Spotter spotter;
    if (engine->Init(window_config, 1) != Status::kOk || spotter.Init(spotter_config) != Status::kOk) {
      throw std::invalid_argument("invalid spotter configuration");
    }
    Resampler30 resampler;
    std::vector<TimedFrame> grid;
    std::vector<std::int64_t> times;
    const std::vector<TimedFrame> frames = LiveFrames(rec, hand);
    for (const TimedFrame& f : frames) {
      if (!resampler.Push(f, &grid)) continue;
      for (const TimedFrame& g : grid) {
        Spot spot;
        bool due = false;
        if (PushLive(*engine, spotter, g.joints, &spot, &due) != Status::kOk) continue;
        times.push_back(g.t_us);
        if (!due) continue;
        const std::optional<std::size_t> tag = TagForSpot(
            tags, file, times[follow ? spot.first : spot.due + 1U - kWindowFrames], times[spot.centre], g.t_us);
        Sample s;
        if (!tag) continue;
        const Status described =
            follow ? engine->DescribeLastUnscaled(SpotFrames(spot), &s.raw) : engine->DescribeUnscaled(&s.raw);
        if (described != Status::kOk) continue;
        s.type = gesture[*tag];
        s.origin = file + " spot at " + std::to_string(static_cast<double>(g.t_us - rec.timestamps_us.front()) / 1e6) + " s";
        d.samples.push_back(std::move(s));
      }
    }
    usable_frames += frames.size() - resampler.unusable();
  }
  bool scaled = false;
  if (!d.samples.empty()) {
    std::vector<const Descriptor*> raws;
    for (const Sample& s : d.samples) raws.push_back(&s.raw);
    try {
      FitScaling(raws, options.scaling, name, &d.descriptor);
      scaled = true;
    } catch (const std::runtime_error&) {
      scaled = false;
    }
  }
  if (!scaled) {
    const std::size_t readable = files.size() - unreadable;
    std::string why;
    if (readable == 0) {
      why = "none of the " + std::to_string(files.size()) + " file(s) could be read (first: " + first_unreadable + ")";
    } else if (usable_frames == 0) {
      why = "no frame of the " + std::to_string(readable) + " readable file(s) is usable (every " + std::string(JointName(hand)) +
            ", HIP_CENTER or SHOULDER_CENTER untracked or implausible)";
    } else if (vocabulary_tags == 0) {
      why = "the " + std::to_string(readable) + " readable file(s) hold no tag of a gesture the gesture map knows";
    } else {
      why = "no spotted movement matched any of the " + std::to_string(vocabulary_tags) + " tag(s) in the " +
            std::to_string(readable) + " readable file(s)";
    }
    if (unreadable > 0 && readable > 0) why += "; " + std::to_string(unreadable) + " file(s) skipped (first: " + first_unreadable + ")";
    throw std::runtime_error(name + ": no spotted gesture windows to pretrain on: " + why);
  }
  for (Sample& s : d.samples) s.scaled = ScaleDescriptor(s.raw, d.descriptor);
  return d;
}

SpotScore Evaluate(const std::vector<EvalTag>& tags, const std::vector<EvalSpot>& spots) {
  SpotScore s;
  s.tags = tags.size();
  s.spotted = spots.size();
  std::vector<bool> used(spots.size(), false);
  std::vector<double> latencies;
  std::size_t accepted_in = 0;
  std::size_t matched_in = 0;
  std::size_t rejected_out = 0;
  std::vector<std::size_t> order(tags.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tags[a].t_us < tags[b].t_us; });
  for (std::size_t ti : order) {
    const EvalTag& tag = tags[ti];
    (tag.in_vocabulary ? s.in_vocabulary : s.out_of_vocabulary)++;
    std::optional<std::size_t> best;
    for (std::size_t k = 0; k < spots.size(); ++k) {
      const EvalSpot& p = spots[k];
      if (used[k] || p.file != tag.file) continue;
      if (p.decision_us < tag.t_us || p.decision_us - tag.t_us > kMatchWindowUs) continue;
      if (tag.t_us < p.window_first_us || tag.t_us > p.window_last_us) continue;
      if (!best || p.decision_us < spots[*best].decision_us) best = k;
    }
    const bool accepted = best && spots[*best].accepted;
    if (best) {
      used[*best] = true;
      ++s.matched;
      latencies.push_back(static_cast<double>(spots[*best].decision_us - tag.t_us) / 1e6);
    }
    if (tag.in_vocabulary && accepted) ++accepted_in;
    if (tag.in_vocabulary && best) ++matched_in;
    if (!tag.in_vocabulary && !accepted) ++rejected_out;
  }
  auto share = [](std::size_t n, std::size_t of) { return of == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(of); };
  s.precision = share(s.matched, s.spotted);
  s.recall = share(s.matched, s.tags);
  s.f1 = s.precision + s.recall > 0.0 ? 2.0 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  if (!latencies.empty()) {
    std::sort(latencies.begin(), latencies.end());
    const std::size_t n = latencies.size();
    s.latency_median_s = n % 2 == 1 ? latencies[n / 2] : 0.5 * (latencies[n / 2 - 1] + latencies[n / 2]);
    const std::size_t rank = (9 * n + 9) / 10;  // ceil(0.9 n), at least 1
    s.latency_p90_s = latencies[std::min(n, std::max<std::size_t>(rank, 1)) - 1];
  }
  s.accepted_in_vocabulary = share(accepted_in, s.in_vocabulary);
  s.recall_in_vocabulary = share(matched_in, s.in_vocabulary);
  s.rejected_out_of_vocabulary = share(rejected_out, s.out_of_vocabulary);
  for (const EvalSpot& p : spots) s.accepted += p.accepted ? 1U : 0U;
  s.accepted_precision = share(accepted_in, s.accepted);
  s.accepted_recall = s.accepted_in_vocabulary;
  s.accepted_f1 = s.accepted_precision + s.accepted_recall > 0.0
                      ? 2.0 * s.accepted_precision * s.accepted_recall / (s.accepted_precision + s.accepted_recall)
                      : 0.0;
  return s;
}

SpotScore EvaluateFile(const std::vector<EvalTag>& tags, const std::vector<EvalSpot>& spots, const std::string& file) {
  std::vector<EvalTag> t;
  std::vector<EvalSpot> p;
  for (const EvalTag& x : tags) {
    if (x.file == file) t.push_back(x);
  }
  for (const EvalSpot& x : spots) {
    if (x.file == file) p.push_back(x);
  }
  return Evaluate(t, p);
}

}  // namespace beckon::host
