#pragma once
// A turtlesim-compatible robot simulator and a goal controller for it.
//
// Written from docs/turtlesim.md (the behaviour of ROS turtlesim, noetic): a 500 x 500 px
// world, 45 px per unit, a fixed-dt update loop, per-turtle velocity commands with a 1 s
// timeout, teleports, pens that leave trails. Everything runs in *simulation* time: one call
// to TurtleSim::Tick() is one 16 ms update, so runs are deterministic and as fast as the CPU.
//
// The controller (ActionController, MoveToAction) brings a turtle to an action given
// relative to its spawn pose, the way the paper's Fig. 10 shows it: rotate to face the goal
// position, drive straight, rotate to the goal heading -- velocity commands only.
//
// Host only: STL containers, no exceptions thrown (failures are returned).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace beckon::host {

// --- world constants (docs/turtlesim.md) ---------------------------------------------------

inline constexpr int kWorldPixels = 500;        ///< window width and height, px
inline constexpr double kPixelsPerUnit = 45.0;  ///< one unit = the turtle image height
inline constexpr double kWorldSize = (kWorldPixels - 1) / kPixelsPerUnit;  ///< 11.0889 units
inline constexpr double kSpawnX = 5.544445;  ///< turtle1's spawn position, units
inline constexpr double kSpawnY = 5.544445;
inline constexpr double kTickDt_s = 0.016;         ///< fixed update period, s
inline constexpr double kVelocityTimeout_s = 1.0;  ///< a command older than this is dropped
inline constexpr const char* kDefaultTurtle = "turtle1";

/// An 8-bit RGB colour (turtlesim's pen and background are 8-bit).
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};
inline bool operator==(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
inline bool operator!=(Rgb a, Rgb b) { return !(a == b); }

inline constexpr Rgb kBackground{69, 86, 255};  ///< turtlesim's blue canvas
inline constexpr Rgb kDefaultPenColor{179, 184, 255};
inline constexpr int kDefaultPenWidth_px = 3;

/// turtleX/pose: position in units (origin bottom-left, y up), heading in rad (0 faces +x,
/// wrapped to [-pi, pi) by every tick), and the velocities in force during the last tick.
struct TurtlePose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  double linear_velocity = 0.0;   ///< hypot(vx, vy), units/s
  double angular_velocity = 0.0;  ///< rad/s
};

/// turtleX/cmd_vel (geometry_msgs/Twist, the three fields turtlesim reads). Linear
/// velocities are in the turtle's frame (x forward, y left), units/s; angular in rad/s.
struct Twist {
  double linear_x = 0.0;
  double linear_y = 0.0;
  double angular_z = 0.0;
};

/// set_pen(r, g, b, width, off).
struct Pen {
  Rgb color = kDefaultPenColor;
  int width_px = kDefaultPenWidth_px;  ///< 0..255 (ROS sends a uint8); 0 draws a 1 px line
  bool off = false;
};

/// One straight piece of pen trail, in world units, recorded by a tick (or a teleport) while
/// the turtle's pen was on. Segments are kept in drawing order; later ones paint over earlier.
struct TrailSegment {
  std::string turtle;
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = 0.0;
  double y1 = 0.0;
  Rgb color = kDefaultPenColor;
  int width_px = kDefaultPenWidth_px;
};

/// Wraps an angle to (-pi, pi]: the core's WrapToPi (beckon/math.h) in double, so the
/// simulated turtle and the learner share one range. (ROS turtlesim reports [-pi, pi); the
/// two differ only at exactly -pi / +pi, and a heading error of exactly pi turns the turtle
/// counter-clockwise here.) Precondition: finite input.
[[nodiscard]] double WrapAngle(double theta);

/// Converts world units to canvas pixels (y flipped; the pixel grid spans 0..kWorldPixels-1
/// for 0..kWorldSize). Used by the trajectory renderer and the colour sensor.
[[nodiscard]] double WorldToPixelX(double x);
[[nodiscard]] double WorldToPixelY(double y);

/// What one tick did.
struct TickReport {
  double time_s = 0.0;                 ///< simulation time after the tick
  std::vector<std::string> wall_hits;  ///< turtles clamped at a wall during this tick
};

/// The simulated world. Construction spawns turtle1 at (kSpawnX, kSpawnY, 0) with the
/// default pen. Turtles update in spawn order. Not thread-safe; cheap to copy.
///
/// Service calls (SetPen, Teleport*) and commands (SetVelocity) take effect at the next
/// Tick(), like ROS messages processed before the next timer callback; Spawn/Kill/Clear/Reset
/// take effect at once. Calls naming an unknown turtle return false and change nothing.
class TurtleSim {
 public:
  TurtleSim();

  /// spawn: a new turtle at (x, y, theta) with zero velocity and the default pen.
  /// Fails (returns false, nothing changes) on an empty or duplicate name or non-finite
  /// input. A pose outside the world is accepted and clamped by the next tick.
  [[nodiscard]] bool Spawn(double x, double y, double theta, const std::string& name);
  /// kill: removes the turtle. Its trail stays on the canvas.
  [[nodiscard]] bool Kill(const std::string& name);
  /// clear: erases every trail.
  void Clear();
  /// reset: removes all turtles, erases the trails, respawns turtle1 at the centre.
  /// Simulation time keeps running (it is monotonic).
  void Reset();

  /// cmd_vel: replaces the turtle's velocity and stamps it with the current simulation time.
  /// Non-finite components are rejected.
  [[nodiscard]] bool SetVelocity(const std::string& name, const Twist& cmd);
  /// set_pen. Rejects width_px outside 0..255.
  [[nodiscard]] bool SetPen(const std::string& name, const Pen& pen);
  /// teleport_absolute: queued; the next tick moves the turtle to (x, y, theta).
  [[nodiscard]] bool TeleportAbsolute(const std::string& name, double x, double y, double theta);
  /// teleport_relative: queued; the next tick does theta += angular, then moves `linear`
  /// along the new heading.
  [[nodiscard]] bool TeleportRelative(const std::string& name, double linear, double angular);

  /// One update of dt = kTickDt_s for every turtle, in spawn order:
  ///  1. apply its queued teleports in order;
  ///  2. if more than kVelocityTimeout_s of simulation time has passed since its last
  ///     command (measured at the end of this tick), its velocities become 0;
  ///  3. theta += w dt, wrapped to [-pi, pi);
  ///  4. x += (cos th vx - sin th vy) dt, y += (sin th vx + cos th vy) dt with the new theta;
  ///  5. clamp x, y to [0, kWorldSize]; a clamp is a wall hit.
  /// If the pen is on and the position changed (teleports included), one trail segment from
  /// the tick's start position to its end position is recorded.
  /// Cost: O(turtles + queued teleports).
  TickReport Tick();
  /// Tick() n times; returns true if any turtle hit a wall meanwhile.
  bool Run(int ticks);

  /// turtleX/pose, as of the last tick (or the spawn).
  [[nodiscard]] std::optional<TurtlePose> GetPose(const std::string& name) const;
  /// The pose a turtle was spawned with (x, y, theta; velocities 0).
  [[nodiscard]] std::optional<TurtlePose> GetSpawnPose(const std::string& name) const;
  [[nodiscard]] std::optional<Pen> GetPen(const std::string& name) const;
  /// True if the turtle was clamped at a wall in the last tick.
  [[nodiscard]] bool HitWall(const std::string& name) const;
  /// Number of ticks in which the turtle was clamped at a wall since it was spawned.
  [[nodiscard]] std::size_t WallHitCount(const std::string& name) const;
  /// turtleX/color_sensor: the canvas colour under the turtle's position (the last trail
  /// segment whose stroke covers that pixel, else the background).
  [[nodiscard]] std::optional<Rgb> ColorSensor(const std::string& name) const;

  [[nodiscard]] bool HasTurtle(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> TurtleNames() const;
  [[nodiscard]] const std::vector<TrailSegment>& trails() const { return trails_; }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_; }
  /// Simulation time, ticks() * kTickDt_s.
  [[nodiscard]] double time_s() const;

 private:
  struct Teleport {
    bool relative = false;
    double x = 0.0;  // absolute x, or relative linear
    double y = 0.0;
    double theta = 0.0;  // absolute theta, or relative angular
  };
  struct Turtle {
    std::string name;
    TurtlePose pose;
    TurtlePose spawn;
    Twist cmd;
    std::uint64_t cmd_tick = 0;  // ticks_ when the command was given
    Pen pen;
    std::vector<Teleport> teleports;
    bool hit_wall = false;
    std::size_t wall_hits = 0;
  };

  Turtle* Find(const std::string& name);
  const Turtle* Find(const std::string& name) const;

  std::vector<Turtle> turtles_;
  std::vector<TrailSegment> trails_;
  std::uint64_t ticks_ = 0;
};

// --- controller ---------------------------------------------------------------------------

/// An action in the paper's sense: a goal (x, y, theta) relative to the turtle's spawn pose
/// (the start pose (0, 0, 0) of paper section III-G). Units and rad.
struct RelativePose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Proportional gains with saturation, and the stopping rule. Defaults reach any goal in the
/// world in well under max_ticks.
struct ControllerConfig {
  double linear_gain = 4.0;          ///< 1/s: v = gain * distance-ahead, > 0, gain*dt < 1
  double angular_gain = 6.0;         ///< 1/s: w = gain * angle error, > 0, gain*dt < 1
  double max_linear = 2.0;           ///< units/s saturation, > 0
  double max_angular = 2.0;          ///< rad/s saturation, > 0
  double position_tolerance = 0.01;  ///< units: drive phase ends within this, > 0
  double angle_tolerance = 0.01;     ///< rad: final rotation ends within this, > 0
  /// rad: the first rotation faces the goal to within this (tighter than angle_tolerance,
  /// so the straight drive lands within position_tolerance). > 0.
  double facing_tolerance = 0.001;
  /// units: within this distance of the goal the heading is held (the bearing to a point
  /// that close is ill-conditioned); further out the drive steers onto the bearing. >= 0.
  double heading_hold_distance = 0.05;
  int max_ticks = 4000;  ///< give up after this many ticks (64 s), > 0
};

/// Which motion a tick belongs to.
enum class MotionPhase : std::uint8_t { kFace, kDrive, kTurn, kDone };
[[nodiscard]] const char* ToString(MotionPhase phase);

/// Stateful per-tick controller, for callers that run the simulator themselves (e.g. a live
/// teaching UI). Start() fixes the absolute goal; Update() maps the current pose to the next
/// command. Use it as: while (!Done) { cmd = Update(pose); SetVelocity; Tick; }.
class ActionController {
 public:
  explicit ActionController(const ControllerConfig& config = {});
  /// Validates the config; false if a field is out of range (see ControllerConfig).
  [[nodiscard]] bool ConfigValid() const;
  /// Starts a motion from `from` to the absolute goal (x, y, theta). The goal position is
  /// clamped into the world; returns true if it had to be.
  bool Start(const TurtlePose& from, double goal_x, double goal_y, double goal_theta);
  /// The command for the next tick given the current pose. Advances the phase when the
  /// current one is finished (a phase can finish without a tick). Returns a zero twist once
  /// done.
  Twist Update(const TurtlePose& pose);
  [[nodiscard]] MotionPhase phase() const { return phase_; }
  [[nodiscard]] bool done() const { return phase_ == MotionPhase::kDone; }
  [[nodiscard]] double goal_x() const { return goal_x_; }
  [[nodiscard]] double goal_y() const { return goal_y_; }
  [[nodiscard]] double goal_theta() const { return goal_theta_; }

 private:
  ControllerConfig config_;
  MotionPhase phase_ = MotionPhase::kDone;
  double goal_x_ = 0.0;
  double goal_y_ = 0.0;
  double goal_theta_ = 0.0;
};

enum class MoveStatus : std::uint8_t {
  kReached,  ///< within both tolerances
  kTimeout,  ///< max_ticks elapsed first (the turtle is stopped where it is)
  kNoSuchTurtle,
  kInvalidArgument,  ///< non-finite action or an invalid ControllerConfig
};
[[nodiscard]] const char* ToString(MoveStatus status);

/// The outcome of MoveToAction.
struct MoveResult {
  MoveStatus status = MoveStatus::kInvalidArgument;
  bool goal_clamped = false;  ///< the goal lay outside the world and was clamped into it
  bool hit_wall = false;      ///< the simulator clamped the turtle at a wall on the way
  double goal_x = 0.0;        ///< absolute goal actually driven to (after clamping)
  double goal_y = 0.0;
  double goal_theta = 0.0;      ///< wrapped to [-pi, pi)
  int ticks = 0;                ///< ticks spent
  double position_error = 0.0;  ///< final |(x, y) - goal|, units
  double angle_error = 0.0;     ///< final |wrap(theta - goal_theta)|, rad
  /// path[0] is the start pose; path[i] the pose after tick i. phases[i] is the motion
  /// tick i belonged to (phases[0] is the phase at the start).
  std::vector<TurtlePose> path;
  std::vector<MotionPhase> phases;
  /// commands[i] is the velocity command sent for tick i + 1 (what a real turtle's cmd_vel
  /// would receive, one per kTickDt_s).
  std::vector<Twist> commands;

  [[nodiscard]] bool ok() const { return status == MoveStatus::kReached; }
};

/// Absolute goal for an action relative to a spawn pose: the spawn frame composed with the
/// action (x, y rotated by the spawn heading, headings added, wrapped). For turtle1
/// (heading 0) this is (kSpawnX + x, kSpawnY + y, theta).
[[nodiscard]] TurtlePose ComposeAction(const TurtlePose& spawn, const RelativePose& action);

/// Drives `name` from wherever it is now to ComposeAction(spawn pose, action): rotate to
/// face the goal position, drive straight to it, rotate to the goal heading, re-sending
/// velocity commands every tick and finally a zero command. A zero-length action (position
/// already within tolerance) is only a rotation. The paper starts every trial at the spawn
/// pose: use MoveFromSpawn, or Reset() first if the turtle has moved. Queued teleports are
/// applied by the first tick, after the controller has planned from the current pose: Tick()
/// once after teleporting.
/// Other turtles tick along with it. Cost: at most config.max_ticks ticks.
MoveResult MoveToAction(TurtleSim& sim, const std::string& name, const RelativePose& action,
                        const ControllerConfig& config = {});

/// One trial as the paper runs it: puts the turtle back on its spawn pose without drawing
/// (velocity zeroed, pen lifted for a teleport and one tick, then restored), then
/// MoveToAction. With the pen on, sim.trails() gains exactly this trial's path. Costs one
/// tick more than MoveToAction; nothing moves if the action is non-finite or the config
/// invalid.
MoveResult MoveFromSpawn(TurtleSim& sim, const std::string& name, const RelativePose& action,
                         const ControllerConfig& config = {});

}  // namespace beckon::host
