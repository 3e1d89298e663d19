// The statistics descriptor (statistics.h): invariances that make it describe a gesture
// rather than where or how tall the person is, the hand channels' order, and bad input.
#include <doctest/doctest.h>

#include <cmath>

#include "beckon/engine.h"
#include "beckon/math.h"
#include "beckon/statistics.h"

namespace beckon {
namespace {

// A person 2.5 m in front of the sensor, torso 0.5 m, shoulders 0.36 m apart, facing it;
// the right hand pushes forward and back, the left one circles slowly.
BodyFrame Person(std::size_t t) {
  const float phase = 0.08F * static_cast<float>(t);
  float s = 0.0F;
  float c = 0.0F;
  SinCos(phase, &s, &c);
  float s2 = 0.0F;
  float c2 = 0.0F;
  SinCos(0.5F * phase + 1.0F, &s2, &c2);
  BodyFrame f;
  f.hip_centre = Vec3(0.05F, -0.3F, 2.5F);
  f.shoulder_centre = Vec3(0.05F, 0.2F, 2.52F);
  f.shoulder_left = Vec3(-0.13F, 0.2F, 2.53F);
  f.shoulder_right = Vec3(0.23F, 0.2F, 2.51F);
  f.hand_right = Vec3(0.3F + 0.05F * c, 0.1F + 0.02F * s, 2.3F - 0.25F * s);
  f.hand_left = Vec3(-0.3F + 0.1F * c2, -0.1F + 0.1F * s2, 2.45F);
  return f;
}

using Transform = Vec3 (*)(const Vec3&);

BodyFrame Apply(BodyFrame f, Transform g) {
  Vec3* joints[] = {&f.hand_left, &f.hand_right, &f.shoulder_left, &f.shoulder_right, &f.shoulder_centre, &f.hip_centre};
  for (Vec3* j : joints) *j = g(*j);
  return f;
}

Descriptor Describe(Transform g, bool mirror = false) {
  static BodyWindow w;
  static StatisticsScratch scratch;
  w.Clear();
  for (std::size_t t = 0; t < kWindowFrames; ++t) {
    BodyFrame f = Apply(Person(t), g);
    if (mirror) {
      f = Apply(f, [](const Vec3& p) { return Vec3(-p[0], p[1], p[2]); });
      const BodyFrame m = f;
      f.hand_left = m.hand_right;
      f.hand_right = m.hand_left;
      f.shoulder_left = m.shoulder_right;
      f.shoulder_right = m.shoulder_left;
    }
    REQUIRE(CheckBodyFrame(f, 20.0F) == Status::kOk);
    w.Push(f);
  }
  Descriptor d;
  REQUIRE(ExtractStatistics(w, kWindowFrames, scratch, &d) == Status::kOk);
  return d;
}

Vec3 Same(const Vec3& p) { return p; }
Vec3 Moved(const Vec3& p) { return p + Vec3(0.7F, -0.2F, 0.9F); }
Vec3 Scaled(const Vec3& p) { return p * 1.3F; }  // a taller person, or one farther away
Vec3 Turned(const Vec3& p) {  // about the vertical axis through the hip, by 35 degrees
  const Vec3 hip(0.05F, -0.3F, 2.5F);
  const Vec3 q = p - hip;
  float s = 0.0F;
  float c = 0.0F;
  SinCos(0.61086524F, &s, &c);
  return hip + Vec3(c * q[0] - s * q[2], q[1], s * q[0] + c * q[2]);
}

// The window keeps 0.1 mm: against torso lengths of 0.5 m that is 2e-4 of a unit per
// coordinate, and the speed features multiply a step by 30 frames a second.
void CheckNear(const Descriptor& a, const Descriptor& b) {
  for (int k = 0; k < a.size(); ++k) {
    CAPTURE(k);
    CHECK(std::fabs(a[k] - b[k]) <= 2e-3F * (1.0F + std::fabs(a[k])));
  }
}

TEST_CASE("statistics descriptor: moved, scaled and turned about the vertical axis, it stays the same") {
  const Descriptor base = Describe(Same);
  for (int k = 0; k < base.size(); ++k) CHECK(std::isfinite(base[k]));
  CHECK(base[12] > 0.1F);  // the right hand moves: torso lengths per second
  CHECK(base[12 + 2] > base[12 + 1]);  // mostly toward the sensor, little up and down
  CheckNear(base, Describe(Moved));
  CheckNear(base, Describe(Scaled));
  CheckNear(base, Describe(Turned));
  // And it is not blind: another movement describes differently.
  const Descriptor other = Describe([](const Vec3& p) { return p; }, true);
  CHECK((other - base).norm() > 0.1F);
}

TEST_CASE("statistics descriptor: a mirrored person swaps the hand channels (x' mirrored)") {
  const Descriptor base = Describe(Same);
  const Descriptor m = Describe(Same, true);
  for (int hand = 0; hand < 2; ++hand) {
    const int other = 1 - hand;
    for (int axis = 0; axis < 3; ++axis) {
      CAPTURE(hand);
      CAPTURE(axis);
      const float sign = axis == 0 ? -1.0F : 1.0F;
      CHECK(m[3 * hand + axis] == doctest::Approx(sign * base[3 * other + axis]).epsilon(1e-3));
      CHECK(m[6 + 3 * hand + axis] == doctest::Approx(base[6 + 3 * other + axis]).epsilon(1e-3));
      CHECK(m[12 + 3 * hand + axis] == doctest::Approx(base[12 + 3 * other + axis]).epsilon(1e-3));
    }
  }
  CHECK(m[18] == doctest::Approx(base[18]).epsilon(1e-4));
  CHECK(m[19] == doctest::Approx(base[19]).epsilon(1e-3));
}

TEST_CASE("statistics descriptor: too few frames, bad frames") {
  static BodyWindow w;
  static StatisticsScratch scratch;
  w.Clear();
  Descriptor d = Descriptor::Constant(7.0F);
  for (std::size_t t = 0; t < kMinStatisticsFrames - 1; ++t) w.Push(Person(t));
  CHECK(ExtractStatistics(w, kMinStatisticsFrames - 1, scratch, &d) == Status::kWindowNotFull);
  CHECK(ExtractStatistics(w, kMinStatisticsFrames, scratch, &d) == Status::kWindowNotFull);
  CHECK(d == Descriptor::Constant(7.0F));
  w.Push(Person(99));
  CHECK(ExtractStatistics(w, kMinStatisticsFrames, scratch, &d) == Status::kOk);

  BodyFrame f = Person(0);
  f.hand_left[1] = std::nanf("");
  CHECK(CheckBodyFrame(f, 20.0F) == Status::kNonFiniteInput);
  f = Person(0);
  f.shoulder_right = Vec3::Zero();
  CHECK(CheckBodyFrame(f, 20.0F) == Status::kUntrackedFrame);
  f = Person(0);
  f.hip_centre = f.shoulder_centre + Vec3(0.0F, 0.01F, 0.0F);
  CHECK(CheckBodyFrame(f, 20.0F) == Status::kInputOutOfRange);
  f = Person(0);
  f.hand_right[2] = 25.0F;
  CHECK(CheckBodyFrame(f, 20.0F) == Status::kInputOutOfRange);
}

#if BECKON_WITH_STATISTICS
TEST_CASE("statistics descriptor: through the engine, PushBody then Describe scales by the features") {
  static GngEngine e;
  EngineConfig config;
  config.descriptor.kind = DescriptorKind::kStatistics;
  for (std::size_t k = 0; k < kDescriptorDim; ++k) {
    config.descriptor.features.offset[k] = 0.1F;
    config.descriptor.features.scale[k] = 2.0F;
  }
  REQUIRE(e.Init(config, 3) == Status::kOk);
  Descriptor d;
  CHECK(e.Describe(&d) == Status::kWindowNotFull);
  BodyFrame bad = Person(0);
  bad.hand_right = Vec3::Zero();
  CHECK(e.PushBody(bad) == Status::kUntrackedFrame);
  CHECK(e.body_window().size() == 0);
  for (std::size_t t = 0; t < kWindowFrames; ++t) REQUIRE(e.PushBody(Person(t)) == Status::kOk);
  const Descriptor raw = Describe(Same);
  Descriptor unscaled;
  REQUIRE(e.DescribeUnscaled(&unscaled) == Status::kOk);
  CHECK(unscaled == raw);
  REQUIRE(e.Describe(&d) == Status::kOk);
  for (int k = 0; k < d.size(); ++k) CHECK(d[k] == (raw[k] - 0.1F) / 2.0F);
  // A scale of zero is no config.
  config.descriptor.features.scale[4] = 0.0F;
  CHECK(config.Validate() == Status::kInvalidConfig);
}
TEST_CASE("statistics descriptor: an engine takes the frames of its own descriptor only (one window's storage)") {
  static GngEngine e;
  EngineConfig config;
  config.descriptor.kind = DescriptorKind::kStatistics;
  for (std::size_t k = 0; k < kDescriptorDim; ++k) config.descriptor.features.scale[k] = 1.0F;
  REQUIRE(e.Init(config, 3) == Status::kOk);
  for (std::size_t t = 0; t < 10; ++t) REQUIRE(e.PushBody(Person(t)) == Status::kOk);
  CHECK(e.PushFrame(Vec3(0.1F, 0.2F, 2.0F)) == Status::kWrongDescriptor);  // nothing changes
  CHECK(e.body_window().size() == 10);
  BodyWindow one;
  one.Push(Person(9));
  CHECK(e.body_window().at(9).hand[0] == one.at(0).hand[0]);
  CHECK(e.window().size() == 0);  // a statistics engine has no window of the paper's
  // Init with the paper's descriptor: its window, empty; body frames refused.
  REQUIRE(e.Init(EngineConfig{}, 3) == Status::kOk);
  CHECK(e.window().size() == 0);
  CHECK(e.body_window().size() == 0);
  CHECK(e.PushBody(Person(0)) == Status::kWrongDescriptor);
  CHECK(e.window().size() == 0);
  REQUIRE(e.PushFrame(Vec3(0.1F, 0.2F, 2.0F)) == Status::kOk);
  CHECK(e.window().size() == 1);
  CHECK(e.window().at(0) == Vec3(0.1F, 0.2F, 2.0F));
  // And back: the body window starts empty, not with the paper's frames reinterpreted.
  REQUIRE(e.Init(config, 3) == Status::kOk);
  CHECK(e.body_window().size() == 0);
  Descriptor d;
  CHECK(e.Describe(&d) == Status::kWindowNotFull);
}
#else
TEST_CASE("statistics descriptor: an engine compiled without it refuses a statistics config as unsupported") {
  EngineConfig config;
  config.descriptor.kind = DescriptorKind::kStatistics;
  CHECK(config.Validate() == Status::kUnsupportedFeature);
}
#endif

}  // namespace
}  // namespace beckon
