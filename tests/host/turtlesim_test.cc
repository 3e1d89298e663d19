// TurtleSim (docs/turtlesim.md) and the rotate-drive-rotate controller.
#include "robot/turtlesim.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace bh = beckon::host;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = bh::kTickDt_s;

bh::TurtlePose PoseOf(const bh::TurtleSim& sim, const std::string& name = "turtle1") {
  const auto pose = sim.GetPose(name);
  REQUIRE(pose.has_value());
  return *pose;
}

// turtle1 alone, at the spawn pose, standing still: as a simulator starts and after Reset.
void CheckOnlyTurtle1AtSpawn(const bh::TurtleSim& sim) {
  const std::vector<std::string> names = sim.TurtleNames();
  REQUIRE(names.size() == 1);
  CHECK(names[0] == "turtle1");
  const bh::TurtlePose p = PoseOf(sim);
  CHECK(p.x == 5.544445);
  CHECK(p.y == 5.544445);
  CHECK(p.theta == 0.0);
  CHECK(p.linear_velocity == 0.0);
  CHECK(p.angular_velocity == 0.0);
}

// Distance from (px, py) to the infinite line through a and b.
double LineDistance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax;
  const double dy = by - ay;
  return std::fabs(dx * (py - ay) - dy * (px - ax)) / std::hypot(dx, dy);
}

}  // namespace

TEST_CASE("turtlesim: world constants and spawn pose") {
  CHECK(bh::kWorldSize == doctest::Approx(11.088889).epsilon(1e-6));
  bh::TurtleSim sim;
  CheckOnlyTurtle1AtSpawn(sim);
  const bh::Pen pen = *sim.GetPen("turtle1");
  CHECK(pen.color == bh::Rgb{179, 184, 255});
  CHECK(pen.width_px == 3);
  CHECK_FALSE(pen.off);
  // No command: ticking leaves it where it is.
  sim.Run(10);
  CHECK(PoseOf(sim).x == 5.544445);
  CHECK(sim.time_s() == doctest::Approx(10 * kDt));
}

TEST_CASE("turtlesim: world to pixel mapping flips y") {
  CHECK(bh::WorldToPixelX(0.0) == 0.0);
  CHECK(bh::WorldToPixelX(bh::kWorldSize) == doctest::Approx(499.0));
  CHECK(bh::WorldToPixelY(0.0) == doctest::Approx(499.0));
  CHECK(bh::WorldToPixelY(bh::kWorldSize) == doctest::Approx(0.0));
}

TEST_CASE("turtlesim: driving into a wall clamps and flags a wall hit") {
  bh::TurtleSim sim;
  SUBCASE("east wall") {
    bool hit_before_wall = false;
    int ticks = 0;
    while (!sim.HitWall("turtle1") && ticks < 400) {
      hit_before_wall = hit_before_wall || sim.HitWall("turtle1");
      REQUIRE(sim.SetVelocity("turtle1", {2.0, 0.0, 0.0}));
      sim.Tick();
      ++ticks;
    }
    CHECK_FALSE(hit_before_wall);
    REQUIRE(sim.HitWall("turtle1"));
    // (11.0889 - 5.5444) / (2 * 0.016) = 173.3: the 174th tick crosses the wall.
    CHECK(ticks == 174);
    CHECK(PoseOf(sim).x == bh::kWorldSize);
    CHECK(PoseOf(sim).y == 5.544445);
    // Pushing on keeps it pinned at the wall, flagged every tick.
    REQUIRE(sim.SetVelocity("turtle1", {2.0, 0.0, 0.0}));
    const bh::TickReport report = sim.Tick();
    REQUIRE(report.wall_hits.size() == 1);
    CHECK(report.wall_hits[0] == "turtle1");
    CHECK(PoseOf(sim).x == bh::kWorldSize);
    CHECK(sim.WallHitCount("turtle1") == 2);
    // Stopping clears the flag.
    REQUIRE(sim.SetVelocity("turtle1", {}));
    sim.Tick();
    CHECK_FALSE(sim.HitWall("turtle1"));
  }
  SUBCASE("west and south walls, sideways velocity") {
    // Facing +y, linear.y = +2 moves the turtle in -x (left of its heading).
    REQUIRE(sim.Spawn(1.0, 0.5, kPi / 2.0, "t2"));
    bool hit = false;
    for (int i = 0; i < 60; ++i) {
      REQUIRE(sim.SetVelocity("t2", {-1.0, 2.0, 0.0}));
      hit = !sim.Tick().wall_hits.empty() || hit;
    }
    CHECK(hit);
    CHECK(PoseOf(sim, "t2").x == 0.0);
    CHECK(PoseOf(sim, "t2").y == 0.0);
    CHECK(sim.HitWall("t2"));
    CHECK_FALSE(sim.HitWall("turtle1"));
  }
  SUBCASE("west wall alone") {
    REQUIRE(sim.Spawn(0.1, 5.0, kPi, "t3"));
    REQUIRE(sim.SetVelocity("t3", {1.0, 0.0, 0.0}));
    sim.Run(6);  // 0.096 units: still inside
    CHECK_FALSE(sim.HitWall("t3"));
    CHECK(PoseOf(sim, "t3").x == doctest::Approx(0.1 - 6 * kDt));
    sim.Tick();
    CHECK(sim.HitWall("t3"));
    CHECK(PoseOf(sim, "t3").x == 0.0);
    CHECK(PoseOf(sim, "t3").y == doctest::Approx(5.0));
  }
}

TEST_CASE("turtlesim: theta wraps to -pi..pi (-pi excluded), the core's range") {
  CHECK(bh::WrapAngle(0.5) == doctest::Approx(0.5));
  CHECK(bh::WrapAngle(kPi) == kPi);
  CHECK(bh::WrapAngle(-kPi) == kPi);
  CHECK(bh::WrapAngle(3.0 * kPi) == doctest::Approx(kPi));
  CHECK(bh::WrapAngle(-kPi - 0.1) == doctest::Approx(kPi - 0.1));
  CHECK(bh::WrapAngle(7.0) == doctest::Approx(7.0 - 2.0 * kPi));
  CHECK(bh::WrapAngle(std::nextafter(-kPi, -4.0)) <= kPi);
  CHECK(bh::WrapAngle(std::nextafter(-kPi, 0.0)) > -kPi);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = bh::WrapAngle(a);
    CHECK(w > -kPi);
    CHECK(w <= kPi);
    CHECK(std::remainder(w - a, 2.0 * kPi) == doctest::Approx(0.0).epsilon(1e-9));
  }

  bh::TurtleSim sim;
  REQUIRE(sim.Spawn(3.0, 3.0, kPi - 0.01, "t2"));
  REQUIRE(sim.SetVelocity("t2", {0.0, 0.0, 1.0}));
  sim.Tick();  // theta = pi - 0.01 + 0.016 = pi + 0.006 -> -pi + 0.006
  CHECK(PoseOf(sim, "t2").theta == doctest::Approx(-kPi + 0.006).epsilon(1e-9));
  REQUIRE(sim.SetVelocity("t2", {0.0, 0.0, -1.0}));
  sim.Tick();  // back across: -pi + 0.006 - 0.016 -> pi - 0.01
  CHECK(PoseOf(sim, "t2").theta == doctest::Approx(kPi - 0.01).epsilon(1e-9));
}

TEST_CASE("turtlesim: velocity commands time out after 1 s of simulated time") {
  bh::TurtleSim sim;
  const double x0 = PoseOf(sim).x;
  REQUIRE(sim.SetVelocity("turtle1", {1.0, 0.0, 0.5}));
  sim.Run(62);  // 0.992 s: still within the timeout
  CHECK(PoseOf(sim).linear_velocity == 1.0);
  CHECK(PoseOf(sim).angular_velocity == 0.5);
  sim.Tick();  // 1.008 s since the command: dropped
  CHECK(PoseOf(sim).linear_velocity == 0.0);
  CHECK(PoseOf(sim).angular_velocity == 0.0);
  const bh::TurtlePose after = PoseOf(sim);
  sim.Run(200);
  CHECK(PoseOf(sim).x == after.x);
  CHECK(PoseOf(sim).y == after.y);
  CHECK(PoseOf(sim).theta == after.theta);
  // Heading turned 0.5 rad/s for 62 ticks.
  CHECK(after.theta == doctest::Approx(0.5 * 62 * kDt));
  // Path length along an arc = v * moving time; compare chord-corrected via the heading
  // integral: with theta_k = 0.5 k dt the chord is sum of dt (cos, sin)(theta_k).
  double ex = 0.0;
  double ey = 0.0;
  for (int k = 1; k <= 62; ++k) {
    ex += std::cos(0.5 * k * kDt) * kDt;
    ey += std::sin(0.5 * k * kDt) * kDt;
  }
  CHECK(after.x - x0 == doctest::Approx(ex).epsilon(1e-12));
  CHECK(after.y - 5.544445 == doctest::Approx(ey).epsilon(1e-12));

  // Straight: distance travelled is v * (1.0 s rounded to ticks).
  bh::TurtleSim straight;
  REQUIRE(straight.SetVelocity("turtle1", {1.5, 0.0, 0.0}));
  straight.Run(300);
  const double travelled = PoseOf(straight).x - 5.544445;
  CHECK(travelled == doctest::Approx(1.5 * 62 * kDt));
  CHECK(std::fabs(travelled - 1.5 * 1.0) <= 1.5 * kDt);
}

TEST_CASE("turtlesim: straight drive known answer") {
  bh::TurtleSim sim;
  // v = 1 unit/s for 0.5 s (31 ticks of 16 ms, re-sent like a 62.5 Hz publisher).
  const int ticks = static_cast<int>(std::lround(0.5 / kDt));
  for (int i = 0; i < ticks; ++i) {
    REQUIRE(sim.SetVelocity("turtle1", {1.0, 0.0, 0.0}));
    sim.Tick();
  }
  const bh::TurtlePose p = PoseOf(sim);
  CHECK(std::fabs((p.x - 5.544445) - 0.5) <= kDt * 1.0);
  CHECK(p.x - 5.544445 == doctest::Approx(31 * kDt));
  CHECK(p.y == 5.544445);
  CHECK(p.theta == 0.0);
  CHECK(p.linear_velocity == 1.0);

  // The same at a heading of 90 degrees moves +y only.
  bh::TurtleSim up;
  REQUIRE(up.Spawn(2.0, 2.0, kPi / 2.0, "t2"));
  REQUIRE(up.SetVelocity("t2", {1.0, 0.0, 0.0}));
  up.Run(31);
  CHECK(PoseOf(up, "t2").x == doctest::Approx(2.0));
  CHECK(PoseOf(up, "t2").y == doctest::Approx(2.0 + 31 * kDt));
}

TEST_CASE("turtlesim: teleports are queued, applied in order, relative rotates first") {
  bh::TurtleSim sim;
  SUBCASE("relative: theta += angular, then linear along the new heading") {
    REQUIRE(sim.TeleportRelative("turtle1", 1.0, kPi / 2.0));
    CHECK(PoseOf(sim).x == 5.544445);  // not before the next tick
    sim.Tick();
    const bh::TurtlePose p = PoseOf(sim);
    CHECK(p.x == doctest::Approx(5.544445));  // moving first would give x + 1
    CHECK(p.y == doctest::Approx(6.544445));
    CHECK(p.theta == doctest::Approx(kPi / 2.0));
  }
  SUBCASE("absolute then relative") {
    REQUIRE(sim.TeleportAbsolute("turtle1", 1.0, 1.0, 0.0));
    REQUIRE(sim.TeleportRelative("turtle1", 2.0, 0.0));
    sim.Tick();
    CHECK(PoseOf(sim).x == doctest::Approx(3.0));
    CHECK(PoseOf(sim).y == doctest::Approx(1.0));
  }
  SUBCASE("relative then absolute: the absolute one wins") {
    REQUIRE(sim.TeleportRelative("turtle1", 2.0, 0.0));
    REQUIRE(sim.TeleportAbsolute("turtle1", 1.0, 1.0, 0.25));
    sim.Tick();
    CHECK(PoseOf(sim).x == 1.0);
    CHECK(PoseOf(sim).y == 1.0);
    CHECK(PoseOf(sim).theta == 0.25);
  }
  SUBCASE("absolute is clamped into the world and wrapped") {
    REQUIRE(sim.TeleportAbsolute("turtle1", 20.0, -1.0, 4.0));
    sim.Tick();
    CHECK(PoseOf(sim).x == bh::kWorldSize);
    CHECK(PoseOf(sim).y == 0.0);
    CHECK(PoseOf(sim).theta == doctest::Approx(4.0 - 2.0 * kPi));
    CHECK(sim.HitWall("turtle1"));
  }
  CHECK_FALSE(sim.TeleportAbsolute("nobody", 1.0, 1.0, 0.0));
  CHECK_FALSE(sim.TeleportRelative("turtle1", std::nan(""), 0.0));
}

TEST_CASE("turtlesim: the pen records trails only while on") {
  bh::TurtleSim sim;
  SUBCASE("pen off leaves no segment") {
    bh::Pen pen;
    pen.off = true;
    REQUIRE(sim.SetPen("turtle1", pen));
    REQUIRE(sim.SetVelocity("turtle1", {1.0, 0.0, 0.3}));
    sim.Run(30);
    REQUIRE(sim.TeleportAbsolute("turtle1", 1.0, 1.0, 0.0));
    sim.Tick();
    CHECK(sim.trails().empty());
    CHECK(sim.ColorSensor("turtle1") == bh::kBackground);
  }
  SUBCASE("pen on: one segment per moving tick, default then custom colour") {
    REQUIRE(sim.SetVelocity("turtle1", {1.0, 0.0, 0.0}));
    sim.Run(10);
    REQUIRE(sim.trails().size() == 10);
    const bh::TrailSegment& first = sim.trails().front();
    CHECK(first.turtle == "turtle1");
    CHECK(first.x0 == 5.544445);
    CHECK(first.x1 == doctest::Approx(5.544445 + kDt));
    CHECK(first.y0 == first.y1);
    CHECK(first.color == bh::kDefaultPenColor);
    CHECK(first.width_px == 3);
    CHECK(sim.ColorSensor("turtle1") == bh::kDefaultPenColor);

    REQUIRE(sim.SetPen("turtle1", bh::Pen{{255, 0, 0}, 6, false}));
    REQUIRE(sim.SetVelocity("turtle1", {1.0, 0.0, 0.0}));
    sim.Tick();
    REQUIRE(sim.trails().size() == 11);
    CHECK(sim.trails().back().color == bh::Rgb{255, 0, 0});
    CHECK(sim.trails().back().width_px == 6);
    CHECK(sim.trails().back().x0 == sim.trails()[9].x1);  // continuous

    // Standing still adds nothing; a teleport with the pen on draws a line.
    REQUIRE(sim.SetVelocity("turtle1", {}));
    sim.Run(5);
    CHECK(sim.trails().size() == 11);
    REQUIRE(sim.TeleportAbsolute("turtle1", 1.0, 1.0, 0.0));
    sim.Tick();
    CHECK(sim.trails().size() == 12);
    CHECK(sim.trails().back().x1 == 1.0);

    // clear erases trails, keeps the turtles.
    sim.Clear();
    CHECK(sim.trails().empty());
    CHECK(sim.HasTurtle("turtle1"));
  }
  CHECK_FALSE(sim.SetPen("turtle1", bh::Pen{{0, 0, 0}, 256, false}));
}

TEST_CASE("turtlesim: spawn rejects duplicate and empty names, kill removes") {
  bh::TurtleSim sim;
  CHECK_FALSE(sim.Spawn(1.0, 1.0, 0.0, "turtle1"));
  CHECK(sim.Spawn(1.0, 2.0, 0.5, "turtle2"));
  CHECK_FALSE(sim.Spawn(3.0, 3.0, 0.0, "turtle2"));
  CHECK_FALSE(sim.Spawn(3.0, 3.0, 0.0, ""));
  CHECK_FALSE(sim.Spawn(std::nan(""), 3.0, 0.0, "turtle3"));
  REQUIRE(sim.TurtleNames().size() == 2);
  // The failed duplicate did not move the original.
  CHECK(PoseOf(sim, "turtle2").y == 2.0);
  CHECK(sim.GetSpawnPose("turtle2")->theta == 0.5);

  CHECK(sim.Kill("turtle2"));
  CHECK_FALSE(sim.Kill("turtle2"));
  CHECK_FALSE(sim.HasTurtle("turtle2"));
  CHECK_FALSE(sim.SetVelocity("turtle2", {1.0, 0.0, 0.0}));
  CHECK_FALSE(sim.GetPose("turtle2").has_value());
  // The name is free again.
  CHECK(sim.Spawn(4.0, 4.0, 0.0, "turtle2"));
}

TEST_CASE("turtlesim: reset respawns turtle1 at the centre and clears") {
  bh::TurtleSim sim;
  REQUIRE(sim.Spawn(1.0, 1.0, 0.0, "turtle2"));
  REQUIRE(sim.SetVelocity("turtle1", {1.0, 0.5, 1.0}));
  REQUIRE(sim.SetPen("turtle1", bh::Pen{{1, 2, 3}, 9, false}));
  sim.Run(40);
  REQUIRE_FALSE(sim.trails().empty());
  const double t = sim.time_s();

  sim.Reset();
  CheckOnlyTurtle1AtSpawn(sim);
  CHECK(sim.trails().empty());
  CHECK(sim.GetPen("turtle1")->color == bh::kDefaultPenColor);
  // The old command does not survive the reset.
  sim.Run(5);
  CHECK(PoseOf(sim).x == 5.544445);
  CHECK(sim.time_s() > t);  // time is monotonic
}

// --- controller ---------------------------------------------------------------------------

namespace {

// Checks the rotate / drive / rotate structure of a MoveResult: phases never go back, the
// position is fixed while rotating, and the drive follows the straight start-goal line.
void CheckMotionShape(const bh::MoveResult& r, bool expect_face, bool expect_turn) {
  REQUIRE(r.path.size() == r.phases.size());
  REQUIRE(r.path.size() == static_cast<std::size_t>(r.ticks) + 1);
  const bh::TurtlePose start = r.path.front();
  int face = 0;
  int drive = 0;
  int turn = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    CHECK(static_cast<int>(r.phases[i]) >= static_cast<int>(r.phases[i - 1]));
    const bh::TurtlePose& p = r.path[i];
    const bh::TurtlePose& q = r.path[i - 1];
    switch (r.phases[i]) {
      case bh::MotionPhase::kFace:
        ++face;
        CHECK(p.x == start.x);
        CHECK(p.y == start.y);
        CHECK(p.theta != q.theta);
        CHECK(p.linear_velocity == 0.0);
        break;
      case bh::MotionPhase::kDrive:
        ++drive;
        CHECK(LineDistance(p.x, p.y, start.x, start.y, r.goal_x, r.goal_y) < 1e-3);
        CHECK(p.linear_velocity > 0.0);
        // Monotonic approach.
        CHECK(std::hypot(p.x - r.goal_x, p.y - r.goal_y) <
              std::hypot(q.x - r.goal_x, q.y - r.goal_y));
        break;
      case bh::MotionPhase::kTurn:
        ++turn;
        CHECK(p.x == q.x);
        CHECK(p.y == q.y);
        CHECK(p.theta != q.theta);
        break;
      case bh::MotionPhase::kDone:
        FAIL("no tick belongs to kDone");
        break;
    }
  }
  CHECK((face > 0) == expect_face);
  CHECK(drive > 0);
  CHECK((turn > 0) == expect_turn);
}

}  // namespace

TEST_CASE("turtlesim controller: rotate, drive, rotate to the paper's come-closer goal") {
  bh::TurtleSim sim;
  const bh::MoveResult r = bh::MoveToAction(sim, "turtle1", {3.95, 3.95, kPi / 4.0});
  REQUIRE(r.status == bh::MoveStatus::kReached);
  CHECK_FALSE(r.goal_clamped);
  CHECK_FALSE(r.hit_wall);
  const bh::TurtlePose end = PoseOf(sim);
  CHECK(std::hypot(end.x - (5.544445 + 3.95), end.y - (5.544445 + 3.95)) <= 0.01);
  CHECK(std::fabs(bh::WrapAngle(end.theta - kPi / 4.0)) <= 0.01);
  CHECK(r.position_error <= 0.01);
  CHECK(r.angle_error <= 0.01);
  CHECK(r.path.back().x == end.x);
  // Phase 1 turns from 0 toward pi/4 on the spot, increasing.
  REQUIRE(r.phases[1] == bh::MotionPhase::kFace);
  CHECK(r.path[1].theta > r.path[0].theta);
  // Heading pi/4 is the bearing of the goal: the final rotation is (almost) empty.
  CheckMotionShape(r, true, false);
  // The drive took longer than the 1 s command timeout: commands were re-sent.
  CHECK(r.ticks * bh::kTickDt_s > 2.0 * bh::kVelocityTimeout_s);
  // The turtle is left stopped.
  sim.Run(100);
  CHECK(PoseOf(sim).x == end.x);
  CHECK(PoseOf(sim).theta == end.theta);
}

TEST_CASE("turtlesim controller: stop goal (-3.95, -3.95, -3pi/4)") {
  bh::TurtleSim sim;
  const bh::MoveResult r = bh::MoveToAction(sim, "turtle1", {-3.95, -3.95, -3.0 * kPi / 4.0});
  REQUIRE(r.ok());
  const bh::TurtlePose end = PoseOf(sim);
  CHECK(std::hypot(end.x - (5.544445 - 3.95), end.y - (5.544445 - 3.95)) <= 0.01);
  CHECK(std::fabs(bh::WrapAngle(end.theta + 3.0 * kPi / 4.0)) <= 0.01);
  // Turning to -3pi/4 goes clockwise (the short way).
  CHECK(r.path[1].theta < 0.0);
  CheckMotionShape(r, true, false);
}

TEST_CASE("turtlesim controller: all three phases when the heading differs from the bearing") {
  bh::TurtleSim sim;
  bh::Pen pen;
  pen.color = {255, 255, 255};
  REQUIRE(sim.SetPen("turtle1", pen));
  const bh::MoveResult r = bh::MoveToAction(sim, "turtle1", {2.0, -3.0, kPi / 2.0});
  REQUIRE(r.ok());
  CheckMotionShape(r, true, true);
  CHECK(r.path.back().x == doctest::Approx(5.544445 + 2.0).epsilon(0.01 / 7.5));
  CHECK(std::fabs(bh::WrapAngle(r.path.back().theta - kPi / 2.0)) <= 0.01);
  // The pen drew the drive.
  CHECK_FALSE(sim.trails().empty());
}

TEST_CASE("turtlesim controller: zero-length action is only a rotation") {
  bh::TurtleSim sim;
  const bh::MoveResult r = bh::MoveToAction(sim, "turtle1", {0.0, 0.0, -kPi / 2.0});
  REQUIRE(r.ok());
  for (const bh::TurtlePose& p : r.path) {
    CHECK(p.x == 5.544445);
    CHECK(p.y == 5.544445);
  }
  for (std::size_t i = 1; i < r.phases.size(); ++i) CHECK(r.phases[i] == bh::MotionPhase::kTurn);
  CHECK(r.ticks > 0);
  CHECK(r.angle_error <= 0.01);

  // Nothing to do at all: no ticks.
  bh::TurtleSim idle;
  const bh::MoveResult none = bh::MoveToAction(idle, "turtle1", {0.0, 0.0, 0.0});
  CHECK(none.ok());
  CHECK(none.ticks == 0);
  CHECK(none.path.size() == 1);
}

TEST_CASE("turtlesim controller: a goal outside the world is clamped and reported") {
  bh::TurtleSim sim;
  const bh::MoveResult r = bh::MoveToAction(sim, "turtle1", {10.0, 0.0, 0.0});
  REQUIRE(r.ok());
  CHECK(r.goal_clamped);
  CHECK(r.goal_x == bh::kWorldSize);
  CHECK(r.goal_y == 5.544445);
  CHECK(PoseOf(sim).x <= bh::kWorldSize);
  CHECK(PoseOf(sim).x >= bh::kWorldSize - 0.01);

  bh::TurtleSim corner;
  const bh::MoveResult c = bh::MoveToAction(corner, "turtle1", {-8.0, -8.0, kPi});
  REQUIRE(c.ok());
  CHECK(c.goal_clamped);
  CHECK(c.goal_x == 0.0);
  CHECK(c.goal_y == 0.0);
  CHECK(c.goal_theta == doctest::Approx(kPi));  // spawn 0 + pi, wrapped to (-pi, pi]
}

TEST_CASE("turtlesim controller: bounded ticks, bad input") {
  bh::TurtleSim sim;
  bh::ControllerConfig cfg;
  cfg.max_ticks = 10;
  const bh::MoveResult r = bh::MoveToAction(sim, "turtle1", {3.95, 3.95, 0.0}, cfg);
  CHECK(r.status == bh::MoveStatus::kTimeout);
  CHECK(r.ticks == 10);
  CHECK(r.path.size() == 11);
  // Left stopped after a timeout, too.
  const bh::TurtlePose stopped = PoseOf(sim);
  sim.Run(10);
  CHECK(PoseOf(sim).theta == stopped.theta);

  CHECK(bh::MoveToAction(sim, "nobody", {1.0, 1.0, 0.0}).status == bh::MoveStatus::kNoSuchTurtle);
  CHECK(bh::MoveToAction(sim, "turtle1", {std::nan(""), 1.0, 0.0}).status ==
        bh::MoveStatus::kInvalidArgument);
  bh::ControllerConfig bad;
  bad.linear_gain = 100.0;  // gain * dt >= 1 would overshoot
  CHECK(bh::MoveToAction(sim, "turtle1", {1.0, 1.0, 0.0}, bad).status ==
        bh::MoveStatus::kInvalidArgument);
  CHECK(std::string(bh::ToString(bh::MoveStatus::kTimeout)) == "timeout");
}

TEST_CASE("turtlesim controller: actions are relative to the spawn pose") {
  const bh::TurtlePose goal = bh::ComposeAction({2.0, 2.0, kPi / 2.0, 0.0, 0.0}, {1.0, 0.0, 0.5});
  CHECK(goal.x == doctest::Approx(2.0));
  CHECK(goal.y == doctest::Approx(3.0));
  CHECK(goal.theta == doctest::Approx(kPi / 2.0 + 0.5));

  bh::TurtleSim sim;
  REQUIRE(sim.Spawn(2.0, 2.0, kPi / 2.0, "t2"));
  // Move turtle t2 away first: the goal stays relative to where it spawned.
  REQUIRE(sim.TeleportAbsolute("t2", 6.0, 6.0, 0.0));
  sim.Tick();
  const bh::MoveResult r = bh::MoveToAction(sim, "t2", {1.0, 0.0, 0.0});
  REQUIRE(r.ok());
  CHECK(PoseOf(sim, "t2").x == doctest::Approx(2.0).epsilon(0.005));
  CHECK(PoseOf(sim, "t2").y == doctest::Approx(3.0).epsilon(0.005));
  CHECK(std::fabs(bh::WrapAngle(PoseOf(sim, "t2").theta - kPi / 2.0)) <= 0.01);
  // turtle1 ticked along but had no command.
  CHECK(PoseOf(sim, "turtle1").x == 5.544445);
}

TEST_CASE("turtlesim controller: stepwise ActionController drives a live sim") {
  bh::TurtleSim sim;
  bh::ActionController ctl;
  REQUIRE(ctl.ConfigValid());
  CHECK_FALSE(ctl.Start(PoseOf(sim), 8.0, 3.0, 1.0 + 2.0 * kPi));
  CHECK(ctl.goal_theta() == doctest::Approx(1.0));  // wrapped
  CHECK(ctl.phase() == bh::MotionPhase::kFace);
  int ticks = 0;
  while (!ctl.done() && ticks < 4000) {
    const bh::Twist cmd = ctl.Update(PoseOf(sim));
    if (ctl.done()) break;
    REQUIRE(sim.SetVelocity("turtle1", cmd));
    sim.Tick();
    ++ticks;
  }
  CHECK(ctl.done());
  CHECK(std::hypot(PoseOf(sim).x - 8.0, PoseOf(sim).y - 3.0) <= 0.01);
  CHECK(std::fabs(bh::WrapAngle(PoseOf(sim).theta - 1.0)) <= 0.01);
  CHECK(std::string(bh::ToString(ctl.phase())) == "done");
}

TEST_CASE("turtlesim controller: MoveFromSpawn starts each trial at the spawn pose") {
  bh::TurtleSim sim;
  REQUIRE(bh::MoveToAction(sim, "turtle1", {3.95, 3.95, kPi / 4.0}).ok());
  const std::size_t first_trail = sim.trails().size();
  REQUIRE(first_trail > 0);
  const bh::MoveResult r = bh::MoveFromSpawn(sim, "turtle1", {3.95, -3.95, -kPi / 4.0});
  REQUIRE(r.ok());
  // The path starts on the spawn pose, not where the last trial ended.
  CHECK(r.path.front().x == 5.544445);
  CHECK(r.path.front().y == 5.544445);
  CHECK(r.path.front().theta == 0.0);
  // The way back was not drawn: the new segments start at the spawn position.
  REQUIRE(sim.trails().size() > first_trail);
  CHECK(sim.trails()[first_trail].x0 == 5.544445);
  CHECK(sim.trails()[first_trail].y0 == 5.544445);
  CHECK_FALSE(sim.GetPen("turtle1")->off);  // pen restored
  CHECK(std::hypot(PoseOf(sim).x - (5.544445 + 3.95), PoseOf(sim).y - (5.544445 - 3.95)) <= 0.01);
  // Bad input moves nothing.
  const bh::TurtlePose before = PoseOf(sim);
  CHECK(bh::MoveFromSpawn(sim, "turtle1", {std::nan(""), 0.0, 0.0}).status ==
        bh::MoveStatus::kInvalidArgument);
  CHECK(PoseOf(sim).x == before.x);
  CHECK(bh::MoveFromSpawn(sim, "nobody", {}).status == bh::MoveStatus::kNoSuchTurtle);
}
