#pragma once
// Private to the teaching session's files: teach_session.cc (the session's calls),
// teach_state.cc (the state the page and the terminal show), teach_data.cc (what the buttons
// perform) and teach_live.cc (teach --stream).
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "people/simulated_teacher.h"
#include "teach/teach.h"

namespace beckon::host {

struct TeachSession::Episode {
  std::optional<Gesture> gesture;
  Decision decision;
  std::string by;
  std::uint64_t seq = 0;
  bool rewarded = false;
  std::optional<int> reward;  ///< the reward given (a loaded model closes the episode without one)
  Reached reached;  ///< where the turtle really ended, relative to the spawn
  bool hit_wall = false;
};

// Everything a reward changes, as it was before it. The engine is kept as its bytes: an
// engine holds only values (no pointers), so a copy of its bytes restores it exactly.
struct TeachSession::Snapshot {
  std::vector<unsigned char> engine;
  Episode last;
  Text last_text;
  std::optional<std::string> dropped;  ///< the history's oldest entry, if the reward pushed it out
  std::array<std::array<std::uint32_t, 4>, kMaxGestures + 1> counts{};
};

namespace teach_detail {

constexpr std::size_t kUnlabelled = kMaxGestures;  // counts_ row of uploads without a gesture
constexpr double kPi = 3.14159265358979323846;

inline double R4(double v) { return std::round(v * 1e4) / 1e4; }
inline double R4(float v) { return R4(static_cast<double>(v)); }

inline std::string Fixed2(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}
inline std::string Fixed2(float v) { return Fixed2(static_cast<double>(v)); }

/// A JSON number: the shortest text that reads back as v (null if v is not finite, as nlohmann
/// writes it).
inline void AppendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char text[32];
  out.append(text, std::to_chars(text, text + sizeof text, v).ptr);
}
template <typename Integer, std::enable_if_t<std::is_integral_v<Integer>, int> = 0>
inline void AppendNumber(std::string& out, Integer v) {
  char text[24];
  out.append(text, std::to_chars(text, text + sizeof text, v).ptr);
}

/// A JSON array of numbers rounded as R4 rounds them: [a,b,...].
inline void AppendRounded(std::string& out, std::initializer_list<double> values) {
  out += '[';
  for (const double v : values) {
    if (out.back() != '[') out += ',';
    AppendNumber(out, R4(v));
  }
  out += ']';
}

inline nlohmann::json PoseJson(const beckon::Pose& p) {
  return {{"x", R4(p.x)}, {"y", R4(p.y)}, {"theta", R4(p.theta)}};
}
inline nlohmann::json PoseJson(const host::TurtlePose& p) {
  return {{"x", R4(p.x)}, {"y", R4(p.y)}, {"theta", R4(p.theta)}};
}

/// The windows a recording yields; a recording whose format cuts windows on tags but that has
/// none (an MSRC-12 file without its tagstream) gives its centred take instead.
std::vector<RecordedWindow> WindowsOf(const Recording& rec, const DatasetOptions& options);

/// The medoid of gesture g's windows in raw descriptor space (the window nearest all others),
/// or nullptr if there is none.
const GestureWindow* MedoidWindow(const std::vector<GestureWindow>& windows, Gesture g);

}  // namespace teach_detail
}  // namespace beckon::host
