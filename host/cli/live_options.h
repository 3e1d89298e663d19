#pragma once
// Options shared by the live commands (spot, play, replay/teach --robot-out): the spotter's
// thresholds, rejection, stream handling, and the robot's velocity commands out.
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "beckon/actions.h"
#include "beckon/options.h"
#include "datasets/dataset.h"
#include "live/live.h"
#include "formats/live_io.h"
#include "beckon/spotter.h"

namespace beckon::cli {

// The spotter's defaults are SpotterConfig's (spotter.h), through the registry (beckon/options.h);
// but the live commands spot with kFollow, the person spotter.
struct LiveOptions {
  double open = options::kOpen.fallback;
  double close = options::kClose.fallback;
  int smooth = static_cast<int>(options::kSmooth.fallback);
  int min_frames = static_cast<int>(options::kMinFrames.fallback);
  int max_frames = static_cast<int>(options::kMaxFrames.fallback);
  std::string centre = options::Spell(options::kCentre, SpotterConfig{}.centre);
  std::string spotter = options::Spell(options::kSpotter, SpotMode::kFollow);
  int lead_frames = static_cast<int>(options::kLeadFrames.fallback);
  // follow: when a movement ends
  int hold_frames = static_cast<int>(options::kHoldFrames.fallback);
  int still_frames = static_cast<int>(options::kStillFrames.fallback);
  double still_speed = options::kStillSpeed.fallback;
  double end_share = options::kEndShare.fallback;
  double split_share = options::kSplitShare.fallback;
  int settle_frames = static_cast<int>(options::kSettleFrames.fallback);
  double reject_quantile = 0.85;
  std::string reject_from = "new-people";
  double reject_scale = 1.0;
  bool no_reject = false;
  int stall_ms = 2000;
  double idle_s = 10.0;
  int connections = 0;
  bool allow_remote = false;
  std::string robot_out;
};

void AddLiveOptions(CLI::App& app, LiveOptions& o);
/// Adds only --robot-out (replay, teach).
void AddRobotOutOption(CLI::App& app, std::string& robot_out);
SpotterConfig MakeSpotterConfig(const LiveOptions& o);
/// The stream of --stream (ParseEndpoint), listening or on stdin, with --stall-ms and --idle-s.
std::unique_ptr<host::LineSource> MakeLineSource(const host::Endpoint& from, const LiveOptions& o);
host::RejectOptions MakeRejectOptions(const LiveOptions& o);
/// The destination of --robot-out. `own_lines` names what the command itself prints on stdout
/// ("the spot lines"): '-' would mix the robot's commands into them, and is refused.
std::optional<host::Endpoint> RobotOutEndpoint(const std::string& robot_out, bool allow_remote, const std::string& own_lines);
inline std::optional<host::Endpoint> RobotOutEndpoint(const LiveOptions& o, const std::string& own_lines) {
  return RobotOutEndpoint(o.robot_out, o.allow_remote, own_lines);
}
/// The hand a live stream follows: the named joint of --joint, HAND_RIGHT by default. active-hand
/// is HAND_RIGHT with the statistics descriptor (it reads both hands, and the person spotter
/// follows either); the paper's descriptor cannot pick the active hand of a window it has not
/// seen yet, so there it is refused.
host::Joint LiveHand(const host::DatasetOptions& dopt);

/// Every performed action as turtlesim velocity commands, JSON lines
/// {"t": s, "linear_x": v, "angular_z": w}, one per simulator tick (16 ms of t) from the
/// decision time, then a zero command (docs/formats.md).
class RobotOut {
 public:
  explicit RobotOut(const std::optional<host::Endpoint>& to);
  void Perform(const Decision& d, double t_s);
  std::size_t lines() const { return lines_; }

 private:
  std::unique_ptr<host::LineSink> sink_;
  std::size_t lines_ = 0;
};

}  // namespace beckon::cli
