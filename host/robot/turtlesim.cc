#include "robot/turtlesim.h"

#include <algorithm>
#include <cmath>

#include "beckon/math.h"

namespace beckon::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

bool Finite(double v) { return std::isfinite(v); }

double Saturate(double v, double limit) { return std::clamp(v, -limit, limit); }

// Distance from point p to segment ab (all in the same 2-D coordinates).
double PointSegmentDistance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0);
  return std::hypot(px - (ax + t * dx), py - (ay + t * dy));
}

}  // namespace

double WrapAngle(double theta) { return WrapToPi(theta, kPi, kTwoPi); }

double WorldToPixelX(double x) { return x * kPixelsPerUnit; }
double WorldToPixelY(double y) { return (kWorldPixels - 1) - y * kPixelsPerUnit; }

// --- TurtleSim ------------------------------------------------------------------------------

TurtleSim::TurtleSim() { Reset(); }

TurtleSim::Turtle* TurtleSim::Find(const std::string& name) {
  for (Turtle& t : turtles_) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const TurtleSim::Turtle* TurtleSim::Find(const std::string& name) const {
  for (const Turtle& t : turtles_) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

bool TurtleSim::Spawn(double x, double y, double theta, const std::string& name) {
  if (name.empty() || Find(name) != nullptr) return false;
  if (!Finite(x) || !Finite(y) || !Finite(theta)) return false;
  Turtle t;
  t.name = name;
  t.pose.x = x;
  t.pose.y = y;
  t.pose.theta = theta;
  t.spawn = t.pose;
  t.cmd_tick = ticks_;
  turtles_.push_back(std::move(t));
  return true;
}

bool TurtleSim::Kill(const std::string& name) {
  const auto it = std::find_if(turtles_.begin(), turtles_.end(),
                               [&](const Turtle& t) { return t.name == name; });
  if (it == turtles_.end()) return false;
  turtles_.erase(it);
  return true;
}

void TurtleSim::Clear() { trails_.clear(); }

void TurtleSim::Reset() {
  turtles_.clear();
  trails_.clear();
  const bool spawned = Spawn(kSpawnX, kSpawnY, 0.0, kDefaultTurtle);
  (void)spawned;  // cannot fail: the world is empty
}

bool TurtleSim::SetVelocity(const std::string& name, const Twist& cmd) {
  Turtle* t = Find(name);
  if (t == nullptr) return false;
  if (!Finite(cmd.linear_x) || !Finite(cmd.linear_y) || !Finite(cmd.angular_z)) return false;
  t->cmd = cmd;
  t->cmd_tick = ticks_;
  return true;
}

bool TurtleSim::SetPen(const std::string& name, const Pen& pen) {
  Turtle* t = Find(name);
  if (t == nullptr) return false;
  if (pen.width_px < 0 || pen.width_px > 255) return false;
  t->pen = pen;
  return true;
}

bool TurtleSim::TeleportAbsolute(const std::string& name, double x, double y, double theta) {
  Turtle* t = Find(name);
  if (t == nullptr) return false;
  if (!Finite(x) || !Finite(y) || !Finite(theta)) return false;
  t->teleports.push_back(Teleport{false, x, y, theta});
  return true;
}

bool TurtleSim::TeleportRelative(const std::string& name, double linear, double angular) {
  Turtle* t = Find(name);
  if (t == nullptr) return false;
  if (!Finite(linear) || !Finite(angular)) return false;
  t->teleports.push_back(Teleport{true, linear, 0.0, angular});
  return true;
}

TickReport TurtleSim::Tick() {
  ++ticks_;
  TickReport report;
  report.time_s = time_s();
  for (Turtle& t : turtles_) {
    TurtlePose& p = t.pose;
    const double start_x = p.x;
    const double start_y = p.y;

    // 1. Teleports, in the order they were requested.
    for (const Teleport& tp : t.teleports) {
      if (tp.relative) {
        p.theta += tp.theta;
        p.x += std::cos(p.theta) * tp.x;
        p.y += std::sin(p.theta) * tp.x;
      } else {
        p.x = tp.x;
        p.y = tp.y;
        p.theta = tp.theta;
      }
    }
    t.teleports.clear();

    // 2. Velocity timeout, in simulation time at the end of this tick. Integer tick counts
    //    keep the comparison exact: a command lasts 62 ticks (0.992 s), the 63rd is idle.
    const double age_s = static_cast<double>(ticks_ - t.cmd_tick) * kTickDt_s;
    if (age_s > kVelocityTimeout_s) t.cmd = Twist{};

    // 3. Heading first, then 4. position along the new heading.
    p.theta = WrapAngle(p.theta + t.cmd.angular_z * kTickDt_s);
    const double c = std::cos(p.theta);
    const double s = std::sin(p.theta);
    p.x += (c * t.cmd.linear_x - s * t.cmd.linear_y) * kTickDt_s;
    p.y += (s * t.cmd.linear_x + c * t.cmd.linear_y) * kTickDt_s;

    // 5. Walls.
    t.hit_wall = p.x < 0.0 || p.x > kWorldSize || p.y < 0.0 || p.y > kWorldSize;
    if (t.hit_wall) {
      p.x = std::clamp(p.x, 0.0, kWorldSize);
      p.y = std::clamp(p.y, 0.0, kWorldSize);
      ++t.wall_hits;
      report.wall_hits.push_back(t.name);
    }

    p.linear_velocity = std::hypot(t.cmd.linear_x, t.cmd.linear_y);
    p.angular_velocity = t.cmd.angular_z;

    if (!t.pen.off && (p.x != start_x || p.y != start_y)) {
      trails_.push_back(
          TrailSegment{t.name, start_x, start_y, p.x, p.y, t.pen.color, t.pen.width_px});
    }
  }
  return report;
}

bool TurtleSim::Run(int ticks) {
  bool hit = false;
  for (int i = 0; i < ticks; ++i) hit = !Tick().wall_hits.empty() || hit;
  return hit;
}

std::optional<TurtlePose> TurtleSim::GetPose(const std::string& name) const {
  const Turtle* t = Find(name);
  if (t == nullptr) return std::nullopt;
  return t->pose;
}

std::optional<TurtlePose> TurtleSim::GetSpawnPose(const std::string& name) const {
  const Turtle* t = Find(name);
  if (t == nullptr) return std::nullopt;
  return t->spawn;
}

std::optional<Pen> TurtleSim::GetPen(const std::string& name) const {
  const Turtle* t = Find(name);
  if (t == nullptr) return std::nullopt;
  return t->pen;
}

bool TurtleSim::HitWall(const std::string& name) const {
  const Turtle* t = Find(name);
  return t != nullptr && t->hit_wall;
}

std::size_t TurtleSim::WallHitCount(const std::string& name) const {
  const Turtle* t = Find(name);
  return t == nullptr ? 0 : t->wall_hits;
}

std::optional<Rgb> TurtleSim::ColorSensor(const std::string& name) const {
  const Turtle* t = Find(name);
  if (t == nullptr) return std::nullopt;
  // Sample the centre of the pixel the turtle stands on.
  const double px = std::floor(WorldToPixelX(t->pose.x)) + 0.5;
  const double py = std::floor(WorldToPixelY(t->pose.y)) + 0.5;
  for (auto it = trails_.rbegin(); it != trails_.rend(); ++it) {
    const double half_width = 0.5 * std::max(it->width_px, 1);
    const double d =
        PointSegmentDistance(px, py, WorldToPixelX(it->x0) + 0.5, WorldToPixelY(it->y0) + 0.5,
                             WorldToPixelX(it->x1) + 0.5, WorldToPixelY(it->y1) + 0.5);
    if (d <= half_width) return it->color;
  }
  return kBackground;
}

bool TurtleSim::HasTurtle(const std::string& name) const { return Find(name) != nullptr; }

std::vector<std::string> TurtleSim::TurtleNames() const {
  std::vector<std::string> names;
  names.reserve(turtles_.size());
  for (const Turtle& t : turtles_) names.push_back(t.name);
  return names;
}

double TurtleSim::time_s() const { return static_cast<double>(ticks_) * kTickDt_s; }

// --- controller -----------------------------------------------------------------------------

const char* ToString(MotionPhase phase) {
  switch (phase) {
    case MotionPhase::kFace:
      return "face";
    case MotionPhase::kDrive:
      return "drive";
    case MotionPhase::kTurn:
      return "turn";
    case MotionPhase::kDone:
      return "done";
  }
  return "?";
}

const char* ToString(MoveStatus status) {
  switch (status) {
    case MoveStatus::kReached:
      return "reached";
    case MoveStatus::kTimeout:
      return "timeout";
    case MoveStatus::kNoSuchTurtle:
      return "no such turtle";
    case MoveStatus::kInvalidArgument:
      return "invalid argument";
  }
  return "?";
}

ActionController::ActionController(const ControllerConfig& config) : config_(config) {}

bool ActionController::ConfigValid() const {
  const ControllerConfig& c = config_;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  return positive(c.linear_gain) && c.linear_gain * kTickDt_s < 1.0 && positive(c.angular_gain) &&
         c.angular_gain * kTickDt_s < 1.0 && positive(c.max_linear) && positive(c.max_angular) &&
         positive(c.position_tolerance) && positive(c.angle_tolerance) &&
         positive(c.facing_tolerance) && std::isfinite(c.heading_hold_distance) &&
         c.heading_hold_distance >= 0.0 && c.max_ticks > 0;
}

bool ActionController::Start(const TurtlePose& from, double goal_x, double goal_y, double goal_theta) {
  goal_x_ = std::clamp(goal_x, 0.0, kWorldSize);
  goal_y_ = std::clamp(goal_y, 0.0, kWorldSize);
  goal_theta_ = WrapAngle(goal_theta);
  const double d = std::hypot(goal_x_ - from.x, goal_y_ - from.y);
  phase_ = d <= config_.position_tolerance ? MotionPhase::kTurn : MotionPhase::kFace;
  return goal_x_ != goal_x || goal_y_ != goal_y;
}

Twist ActionController::Update(const TurtlePose& pose) {
  // Each phase may end without a tick; three transitions at most reach kDone.
  for (int transitions = 0; transitions < 4; ++transitions) {
    const double dx = goal_x_ - pose.x;
    const double dy = goal_y_ - pose.y;
    const double distance = std::hypot(dx, dy);
    switch (phase_) {
      case MotionPhase::kFace: {
        if (distance <= config_.position_tolerance) {
          phase_ = MotionPhase::kTurn;
          continue;
        }
        const double error = WrapAngle(std::atan2(dy, dx) - pose.theta);
        if (std::fabs(error) <= config_.facing_tolerance) {
          phase_ = MotionPhase::kDrive;
          continue;
        }
        return Twist{0.0, 0.0, Saturate(config_.angular_gain * error, config_.max_angular)};
      }
      case MotionPhase::kDrive: {
        if (distance <= config_.position_tolerance) {
          phase_ = MotionPhase::kTurn;
          continue;
        }
        // Speed from the distance ahead along the heading (signed, so an overshoot would
        // back up); steer onto the bearing while it is well defined.
        const double ahead = dx * std::cos(pose.theta) + dy * std::sin(pose.theta);
        double w = 0.0;
        if (distance > config_.heading_hold_distance) {
          const double error = WrapAngle(std::atan2(dy, dx) - pose.theta);
          w = Saturate(config_.angular_gain * error, config_.max_angular);
        }
        return Twist{Saturate(config_.linear_gain * ahead, config_.max_linear), 0.0, w};
      }
      case MotionPhase::kTurn: {
        const double error = WrapAngle(goal_theta_ - pose.theta);
        if (std::fabs(error) <= config_.angle_tolerance) {
          phase_ = MotionPhase::kDone;
          continue;
        }
        return Twist{0.0, 0.0, Saturate(config_.angular_gain * error, config_.max_angular)};
      }
      case MotionPhase::kDone:
        return Twist{};
    }
  }
  return Twist{};
}

TurtlePose ComposeAction(const TurtlePose& spawn, const RelativePose& action) {
  const double c = std::cos(spawn.theta);
  const double s = std::sin(spawn.theta);
  TurtlePose goal;
  goal.x = spawn.x + c * action.x - s * action.y;
  goal.y = spawn.y + s * action.x + c * action.y;
  goal.theta = WrapAngle(spawn.theta + action.theta);
  return goal;
}

MoveResult MoveToAction(TurtleSim& sim, const std::string& name, const RelativePose& action,
                        const ControllerConfig& config) {
  MoveResult result;
  const std::optional<TurtlePose> spawn = sim.GetSpawnPose(name);
  const std::optional<TurtlePose> start = sim.GetPose(name);
  if (!spawn || !start) {
    result.status = MoveStatus::kNoSuchTurtle;
    return result;
  }
  ActionController controller(config);
  if (!Finite(action.x) || !Finite(action.y) || !Finite(action.theta) ||
      !controller.ConfigValid()) {
    result.status = MoveStatus::kInvalidArgument;
    return result;
  }

  const TurtlePose goal = ComposeAction(*spawn, action);
  result.goal_clamped = controller.Start(*start, goal.x, goal.y, goal.theta);
  result.goal_x = controller.goal_x();
  result.goal_y = controller.goal_y();
  result.goal_theta = controller.goal_theta();

  TurtlePose pose = *start;
  Twist cmd = controller.Update(pose);
  result.path.push_back(pose);
  result.phases.push_back(controller.phase());
  while (!controller.done() && result.ticks < config.max_ticks) {
    const MotionPhase phase = controller.phase();
    (void)sim.SetVelocity(name, cmd);  // cannot fail: the turtle exists, cmd is finite
    result.commands.push_back(cmd);
    const TickReport report = sim.Tick();
    ++result.ticks;
    if (std::find(report.wall_hits.begin(), report.wall_hits.end(), name) !=
        report.wall_hits.end()) {
      result.hit_wall = true;
    }
    pose = *sim.GetPose(name);
    result.path.push_back(pose);
    result.phases.push_back(phase);
    cmd = controller.Update(pose);
  }
  (void)sim.SetVelocity(name, Twist{});

  result.status = controller.done() ? MoveStatus::kReached : MoveStatus::kTimeout;
  result.position_error = std::hypot(pose.x - result.goal_x, pose.y - result.goal_y);
  result.angle_error = std::fabs(WrapAngle(pose.theta - result.goal_theta));
  return result;
}

MoveResult MoveFromSpawn(TurtleSim& sim, const std::string& name, const RelativePose& action,
                         const ControllerConfig& config) {
  const std::optional<TurtlePose> spawn = sim.GetSpawnPose(name);
  const std::optional<Pen> pen = sim.GetPen(name);
  if (!spawn || !pen) {
    MoveResult result;
    result.status = MoveStatus::kNoSuchTurtle;
    return result;
  }
  if (!Finite(action.x) || !Finite(action.y) || !Finite(action.theta) ||
      !ActionController(config).ConfigValid()) {
    MoveResult result;
    result.status = MoveStatus::kInvalidArgument;
    return result;
  }
  Pen lifted = *pen;
  lifted.off = true;
  // None of these can fail: the turtle exists and every value is finite and in range.
  (void)sim.SetPen(name, lifted);
  (void)sim.SetVelocity(name, Twist{});
  (void)sim.TeleportAbsolute(name, spawn->x, spawn->y, spawn->theta);
  sim.Tick();
  (void)sim.SetPen(name, *pen);
  return MoveToAction(sim, name, action, config);
}

}  // namespace beckon::host
