// teach --stream: the session spots gestures in a live stream (the spotter and rejection of
// `beckon spot`, LiveSpotting), performs the accepted ones and shows the unknown ones.
#include "teach/teach_live.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace beckon::host {

namespace {
double R3(double v) { return std::round(v * 1e3) / 1e3; }
}  // namespace

void TeachSession::EnableLive(const TeachLiveConfig& config) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (config.spotter.Validate() != Status::kOk) throw std::invalid_argument("invalid spotter configuration");
  live_ = std::make_unique<Live>();
  live_->config = config;
  // The model's own threshold (kept in its image); one derived from the data if it has none.
  live_->threshold = EnsureRejectionThreshold(*engine_, data_.dataset, config.reject);
  live_->stream = {{"connected", false}, {"note", "waiting for the stream"}};
  Touch();
}

void TeachSession::LiveConnected() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!live_) return;
  if (live_->spotting) live_->spotting->Reset(live_->config.spotter);
  live_->window.clear();
  live_->trail.clear();
  live_->tags.clear();
  live_->tag_gestures.clear();
  live_->origin_s.reset();
  Touch();
}

void TeachSession::PushLive(const TimedFrame& read, const std::vector<TimedFrame>& grid) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!live_) return;
  Live& L = *live_;
  const double t_s = static_cast<double>(read.t_us) / 1e6;
  if (!L.origin_s) L.origin_s = t_s;
  if (read.tag) {
    if (L.tags.size() >= Live::kKeptTags) {
      L.tags.erase(L.tags.begin());
      L.tag_gestures.erase(L.tag_gestures.begin());
    }
    const std::optional<Gesture> g = data_.options.gestures.ClassifyTag(*read.tag);
    const Tag& t = *read.tag;
    L.tags.push_back({"stream", t.timestamp_us, t.msrc_gesture_id ? "G" + std::to_string(*t.msrc_gesture_id) : t.gesture, g.has_value()});
    L.tag_gestures.push_back(g);
  }
  const Vec3& hand = read.joints.hand;
  if (hand != Vec3::Zero()) {
    if (L.trail.size() >= Live::kTrailFrames) L.trail.pop_front();
    L.trail.push_back({R3(hand.x()), R3(hand.y())});
  }
  // The spotter works on this engine: rebuilt (threshold again) when Reset or Load replaced
  // it, restarted when a button or an upload filled the engine's window in between.
  if (!L.spotting || L.engine != engine_.get()) {
    L.threshold = EnsureRejectionThreshold(*engine_, data_.dataset, L.config.reject);
    L.spotting = std::make_unique<LiveSpotting>(*engine_, L.config.spotter, L.config.reject.enabled);
    L.engine = engine_.get();
    L.window.clear();
    L.episodes_seen = episodes_;
  } else if (L.episodes_seen != episodes_) {
    L.spotting->Reset(L.config.spotter);
    L.window.clear();
    L.episodes_seen = episodes_;
  }
  // An undo can bring back an engine from before its threshold was derived.
  if (!engine_->has_rejection_threshold()) L.threshold = EnsureRejectionThreshold(*engine_, data_.dataset, L.config.reject);
  bool changed = false;
  for (const TimedFrame& g : grid) {
    const std::size_t refused = L.spotting->refused();
    const std::optional<SpotEvent> e = L.spotting->Push(g);
    if (L.spotting->refused() != refused) continue;  // not in the engine's window
    if (L.window.size() >= kWindowFrames) L.window.pop_front();
    L.window.push_back({g.joints.hand.x(), g.joints.hand.y(), g.joints.hand.z()});
    if (!e) continue;
    changed = true;
    ++L.spotted;
    const auto us = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); };
    const std::optional<std::size_t> tag = TagForSpot(L.tags, "stream", us(e->window_first_s), us(e->centre_s), us(e->decision_s));
    const std::optional<Gesture> gesture = tag ? L.tag_gestures[*tag] : std::nullopt;
    nlohmann::json spot = {{"n", L.spotted},
                           {"start_s", R3(e->start_s - *L.origin_s)},
                           {"decision_s", R3(e->decision_s - *L.origin_s)},
                           {"distance", R3(e->distance)},
                           {"threshold", R3(L.threshold)},
                           {"accepted", e->accepted},
                           {"tag", tag ? nlohmann::json(L.tags[*tag].label) : nlohmann::json(nullptr)}};
    if (e->accepted && L.window.size() == kWindowFrames) {
      ++L.accepted;
      const std::vector<Point3> frames(L.window.begin(), L.window.end());
      char origin[64];
      std::snprintf(origin, sizeof origin, "live stream, spotted at %.2f s", e->decision_s - *L.origin_s);
      (void)EpisodeLocked(e->decision, frames, gesture, origin, "live");
      spot["node"] = e->node;
      spot["seq"] = episodes_;  // the episode just performed
      L.episodes_seen = episodes_;
    } else {
      ++L.unknown;  // nothing moves, nothing is learned
      spot["accepted"] = false;
      spot["verdict"] = e->status == Status::kOk ? "unknown" : StatusName(e->status);
    }
    if (L.spots.size() >= Live::kShownSpots) L.spots.pop_back();
    L.spots.push_front(spot);
  }
  if (changed || ++L.frames_since_touch >= 3) {  // the trail at 10 Hz
    L.frames_since_touch = 0;
    Touch();
  }
}

void TeachSession::LiveStatus(const std::string& what, const LineStream& lines, const Resampler30& resampler) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!live_) return;
  nlohmann::json& s = live_->stream;
  const bool news = !what.empty() || s.value("malformed", std::size_t{0}) != lines.malformed();
  if (!what.empty()) {
    s["note"] = what;
    s["connected"] = what == "connected" || (s["connected"].get<bool>() && what.rfind("disconnected", 0) != 0 && what != "ended");
  }
  s["stalled"] = what.rfind("nothing for", 0) == 0;
  s["lines"] = lines.lines();
  s["frames"] = lines.frames();
  s["malformed"] = lines.malformed();
  s["gaps"] = resampler.gaps();
  s["unusable_frames"] = resampler.unusable();
  s["refused_frames"] = live_->spotting ? live_->spotting->refused() : 0;
  const std::vector<std::string>& errors = lines.errors();
  s["errors"] = std::vector<std::string>(errors.size() > 5 ? errors.end() - 5 : errors.begin(), errors.end());
  if (news) Touch();
}

nlohmann::json TeachSession::LiveStateLocked() const {
  const Live& L = *live_;
  nlohmann::json trail = nlohmann::json::array();
  for (const auto& p : L.trail) trail.push_back({p[0], p[1]});
  return {{"source", L.config.source},
          {"reject", L.config.reject.enabled},
          {"threshold", R3(L.threshold)},
          {"stream", L.stream},
          {"trail", trail},
          {"spots", nlohmann::json(std::vector<nlohmann::json>(L.spots.begin(), L.spots.end()))},
          {"counts", {{"spotted", L.spotted}, {"accepted", L.accepted}, {"unknown", L.unknown}}}};
}

}  // namespace beckon::host
