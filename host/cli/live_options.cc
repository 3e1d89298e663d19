#include "live_options.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <stdexcept>
#include <utility>

#include "options.h"
#include "robot/turtlesim.h"

namespace beckon::cli {

void AddLiveOptions(CLI::App& app, LiveOptions& o) {
  const char* g = "Spotting (docs/algorithm.md, \"Extension: spotting gestures in a stream\")";
  AddChoice(app, options::kSpotterOption, o.spotter)->capture_default_str()->group(g);
  using Frames = std::pair<const options::Number*, int*>;
  using Real = std::pair<const options::Number*, double*>;
  for (const Frames& row : {Frames{&options::kLeadFrames, &o.lead_frames}, Frames{&options::kHoldFrames, &o.hold_frames},
                            Frames{&options::kStillFrames, &o.still_frames}}) {
    AddNumber(app, *row.first, *row.second)->capture_default_str()->group(g);
  }
  for (const Real& row : {Real{&options::kStillSpeed, &o.still_speed}, Real{&options::kEndShare, &o.end_share},
                          Real{&options::kSplitShare, &o.split_share}}) {
    AddNumber(app, *row.first, *row.second)->capture_default_str()->group(g);
  }
  AddNumber(app, options::kSettleFrames, o.settle_frames)->capture_default_str()->group(g);
  for (const Real& row : {Real{&options::kOpen, &o.open}, Real{&options::kClose, &o.close}}) {
    AddNumber(app, *row.first, *row.second)->capture_default_str()->group(g);
  }
  for (const Frames& row : {Frames{&options::kSmooth, &o.smooth}, Frames{&options::kMinFrames, &o.min_frames},
                            Frames{&options::kMaxFrames, &o.max_frames}}) {
    AddNumber(app, *row.first, *row.second)->capture_default_str()->group(g);
  }
  AddChoice(app, options::kCentreOption, o.centre)->capture_default_str()->group(g);
  const char* r = "Rejection";
  app.add_option("--reject-quantile", o.reject_quantile,
                 "threshold = this quantile of the training windows' nearest-node distances ...")
      ->check(CLI::Range(0.01, 1.0))->capture_default_str()->group(r);
  app.add_option("--reject-from", o.reject_from,
                 "the distances the threshold is taken from: new-people (each training person's windows against a GNG "
                 "pretrained on the others: how far a person the network never saw sits) or training (against the GNG "
                 "itself, issue 10's)")
      ->check(CLI::IsMember({"new-people", "training"}))->capture_default_str()->group(r);
  app.add_option("--reject-scale", o.reject_scale, "... times this")->check(CLI::Range(0.01, 100.0))->capture_default_str()->group(r);
  app.add_flag("--no-reject", o.no_reject, "accept every spotted movement (the faithful engine has no rejection)")->group(r);
  const char* s = "Live stream";
  app.add_option("--stall-ms", o.stall_ms, "report a stream that sends nothing for this long")
      ->check(CLI::Range(50, 600000))->capture_default_str()->group(s);
  app.add_option("--idle-s", o.idle_s,
                 "TCP: a peer that sends no line for this many seconds is disconnected, so that the next one (the "
                 "real sensor) gets the stream; a sensor sends 30 lines a second (0: never)")
      ->check(CLI::Range(0.0, 86400.0))->capture_default_str()->group(s);
  app.add_option("--connections", o.connections,
                 "TCP: end after this many peers have come and gone (0: wait for the next one forever)")
      ->check(CLI::Range(0, 1000000))->capture_default_str()->group(s);
  app.add_flag("--allow-remote", o.allow_remote, "allow a TCP address other than 127.0.0.1")->group(s);
  AddRobotOutOption(app, o.robot_out);
}

void AddRobotOutOption(CLI::App& app, std::string& robot_out) {
  app.add_option("--robot-out", robot_out,
                 "also send every performed action as turtlesim velocity commands, JSON lines "
                 "{\"t\",\"linear_x\",\"angular_z\"} at the simulator's 16 ms rate: a FILE or "
                 "tcp://127.0.0.1:PORT (connects); not '-': stdout carries the command's own lines; see docs/formats.md")
      ->group("Live stream");
}

SpotterConfig MakeSpotterConfig(const LiveOptions& o) {
  SpotterConfig c;
  c.open_ratio = static_cast<float>(o.open);
  c.close_ratio = static_cast<float>(o.close);
  c.smooth_frames = static_cast<std::uint16_t>(o.smooth);
  c.min_frames = static_cast<std::uint16_t>(o.min_frames);
  c.max_frames = static_cast<std::uint16_t>(o.max_frames);
  c.centre = ParseChoice(options::kCentre, o.centre);
  c.mode = ParseChoice(options::kSpotter, o.spotter);
  c.lead_frames = static_cast<std::uint16_t>(o.lead_frames);
  c.hold_frames = static_cast<std::uint16_t>(o.hold_frames);
  c.still_frames = static_cast<std::uint16_t>(o.still_frames);
  c.still_speed = static_cast<float>(o.still_speed);
  c.end_share = static_cast<float>(o.end_share);
  c.split_share = static_cast<float>(o.split_share);
  c.settle_frames = static_cast<std::uint16_t>(o.settle_frames);
  if (c.Validate() != Status::kOk) throw std::invalid_argument("spotter settings: need --close <= --open and --min-frames <= --max-frames");
  return c;
}

std::unique_ptr<host::LineSource> MakeLineSource(const host::Endpoint& from, const LiveOptions& o) {
  const auto idle = std::chrono::milliseconds(static_cast<std::int64_t>(o.idle_s * 1000.0 + 0.5));
  return std::make_unique<host::LineSource>(from, host::LineStream::kMaxLineBytes, std::chrono::milliseconds(o.stall_ms), idle);
}

host::RejectOptions MakeRejectOptions(const LiveOptions& o) {
  host::RejectOptions r;
  r.enabled = !o.no_reject;
  r.quantile = o.reject_quantile;
  r.scale = o.reject_scale;
  r.leave_one_out = o.reject_from == "new-people";
  return r;
}

std::optional<host::Endpoint> RobotOutEndpoint(const std::string& robot_out, bool allow_remote, const std::string& own_lines) {
  if (robot_out.empty()) return std::nullopt;
  const host::Endpoint to = host::ParseEndpoint(robot_out, true, allow_remote);
  if (to.kind == host::Endpoint::Kind::kStdio) {
    throw std::invalid_argument("--robot-out -: stdout carries " + own_lines +
                                " already, and the robot's commands would be mixed into them; send the commands to a "
                                "FILE or to tcp://127.0.0.1:PORT");
  }
  return to;
}

host::Joint LiveHand(const host::DatasetOptions& dopt) {
  if (!dopt.joint) return host::Joint::kHandRight;
  if (dopt.joint->is_active_hand()) {
    // The statistics descriptor reads both hands, and the person spotter follows whichever
    // moves: the active hand needs no choice; HAND_RIGHT is only the joint every frame must have.
    if (dopt.descriptor.kind == DescriptorKind::kStatistics) return host::Joint::kHandRight;
    throw std::invalid_argument("--joint active-hand cannot be followed live by --descriptor instants (the paper's "
                                "descriptor follows one named joint); name a joint, or use --descriptor statistics");
  }
  return dopt.joint->joint();
}

RobotOut::RobotOut(const std::optional<host::Endpoint>& to) {
  if (to) sink_ = std::make_unique<host::LineSink>(*to, std::chrono::milliseconds(5000));
}

void RobotOut::Perform(const Decision& d, double t_s) {
  if (!sink_) return;
  host::TurtleSim sim;
  const host::MoveResult m = host::MoveFromSpawn(sim, host::kDefaultTurtle, {d.action.x, d.action.y, d.action.theta});
  std::string text;
  auto line = [&](double t, double v, double w) {
    text += nlohmann::json{{"t", t}, {"linear_x", v}, {"angular_z", w}}.dump() + "\n";
    ++lines_;
  };
  for (std::size_t i = 0; i < m.commands.size(); ++i) {
    line(t_s + static_cast<double>(i) * host::kTickDt_s, m.commands[i].linear_x, m.commands[i].angular_z);
  }
  line(t_s + static_cast<double>(m.commands.size()) * host::kTickDt_s, 0.0, 0.0);  // stop
  if (!sink_->Write(text)) throw std::runtime_error("--robot-out: the receiver went away");
}

}  // namespace beckon::cli
