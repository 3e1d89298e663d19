#pragma once
// The live input of a teaching session (teach --stream), private to the session's files
// (teach_internal.h lists them).
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "live/live.h"
#include "teach/teach.h"

namespace beckon::host {

struct TeachSession::Live {
  static constexpr std::size_t kTrailFrames = 90;  // 3 s of the hand at 30 Hz
  static constexpr std::size_t kShownSpots = 12;
  static constexpr std::size_t kKeptTags = 64;

  TeachLiveConfig config;
  std::unique_ptr<LiveSpotting> spotting;
  const GngEngine* engine = nullptr;  // the engine `spotting` was made for (Reset and Load replace it)
  float threshold = 0.0F;
  std::uint64_t episodes_seen = 0;    // another performance in between: the engine's window left the stream
  std::deque<Point3> window;          // the last kWindowFrames 30 Hz hand positions: the engine's window
  std::deque<std::array<double, 2>> trail;
  std::vector<EvalTag> tags;          // the stream's recent tags: they label a spot
  std::vector<std::optional<Gesture>> tag_gestures;
  std::deque<nlohmann::json> spots;   // newest first
  std::uint64_t spotted = 0, accepted = 0, unknown = 0;
  std::optional<double> origin_s;     // the stream's first frame
  std::size_t frames_since_touch = 0;
  nlohmann::json stream = nlohmann::json::object();
};

}  // namespace beckon::host
