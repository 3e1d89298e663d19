// The spotter (spotter.h): segments, window alignment, bad frames, rejection threshold.
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>

#include "beckon/engine.h"
#include "beckon/spotter.h"
#include "test_support.h"

namespace beckon {
namespace {

// A person 2.5 m from the sensor with a 0.5 m torso, the hand at `extension` torso lengths
// from the hip centre; `size` scales the whole skeleton, `dx` moves it sideways.
SpotterFrame Person(float extension, float size = 1.0F, float dx = 0.0F) {
  SpotterFrame f;
  f.hip_centre = Vec3(dx, 0.0F, 2.5F);
  f.shoulder_centre = Vec3(dx, 0.5F * size, 2.5F);
  f.hand = f.hip_centre + Vec3(0.6F, 0.8F, 0.0F) * (0.5F * size * extension);
  return f;
}

// Rest at 0.8, one bump to `height` lasting `length` frames starting at frame `start`,
// shaped as a raised cosine so it has a single peak in its middle.
float Profile(std::uint32_t k, std::uint32_t start, std::uint32_t length, float height) {
  if (k < start || k >= start + length) return 0.8F;
  const float phase = static_cast<float>(k - start) / static_cast<float>(length - 1U);
  return 0.8F + (height - 0.8F) * 0.5F * (1.0F - std::cos(2.0F * 3.14159265F * phase));
}

struct Due {
  Spot spot;
  std::uint32_t at = 0;  // frame index when it came due
};

// Feeds frames 0..n-1 of one bump and collects what came due.
template <class Make>
int Run(Spotter& s, std::uint32_t n, Make make, Due* out, int max_out) {
  int count = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    Spot spot;
    bool is_due = false;
    REQUIRE(s.Push(make(k), &spot, &is_due) == Status::kOk);
    if (is_due && count < max_out) out[count++] = {spot, k};
  }
  return count;
}

// A Spotter is all zero bytes before Init (a static one lives in .bss, not in flash), and
// until Init it is the default config's spotter.
TEST_CASE("spotter: never Init'ed, it is all zero bytes and spots as one Init'ed with the default config") {
  static Spotter fresh;  // static storage: what the firmware declares
  const auto* bytes = reinterpret_cast<const unsigned char*>(&fresh);
  int nonzero = 0;
  for (std::size_t i = 0; i < sizeof fresh; ++i) nonzero += bytes[i] != 0U ? 1 : 0;
  CHECK(nonzero == 0);
  CHECK(fresh.config().smooth_frames == SpotterConfig{}.smooth_frames);
  CHECK(fresh.config().open_ratio == SpotterConfig{}.open_ratio);
  Spotter configured;
  REQUIRE(configured.Init(SpotterConfig{}) == Status::kOk);
  Due a[4];
  Due b[4];
  auto bump = [](std::uint32_t k) { return Person(Profile(k, 40, 60, 1.6F)); };
  const int na = Run(fresh, 400, bump, a, 4);
  const int nb = Run(configured, 400, bump, b, 4);
  REQUIRE(na == 1);
  REQUIRE(nb == na);
  CHECK(a[0].at == b[0].at);
  CHECK(a[0].spot.centre == b[0].spot.centre);
  CHECK(a[0].spot.first == b[0].spot.first);
}

TEST_CASE("spotter config: every field is checked, a bad config changes nothing") {
  Spotter s;
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  SpotterConfig good;
  good.smooth_frames = 5;
  REQUIRE(s.Init(good) == Status::kOk);
  auto bad = [&](auto mutate) {
    SpotterConfig c;
    mutate(c);
    CHECK(c.Validate() == Status::kInvalidConfig);
    CHECK(s.Init(c) == Status::kInvalidConfig);
    CHECK(s.config().smooth_frames == 5);
  };
  bad([](SpotterConfig& c) { c.open_ratio = 0.0F; });
  bad([](SpotterConfig& c) { c.open_ratio = std::numeric_limits<float>::quiet_NaN(); });
  bad([](SpotterConfig& c) { c.close_ratio = c.open_ratio + 0.1F; });
  bad([](SpotterConfig& c) { c.close_ratio = 0.0F; });
  bad([](SpotterConfig& c) { c.max_abs_coordinate_m = 0.0F; });
  bad([](SpotterConfig& c) { c.min_torso_m = -1.0F; });
  bad([](SpotterConfig& c) { c.smooth_frames = 0; });
  bad([](SpotterConfig& c) { c.smooth_frames = kSpotMaxSmooth + 1U; });
  bad([](SpotterConfig& c) { c.min_frames = 7; });
  bad([](SpotterConfig& c) { c.min_frames = 40, c.max_frames = 30; });
  bad([](SpotterConfig& c) { c.max_frames = kWindowFrames + 1U; });
  bad([](SpotterConfig& c) { c.centre = static_cast<SpotCentre>(7); });
  bad([](SpotterConfig& c) { c.mode = static_cast<SpotMode>(7); });
#if BECKON_WITH_FOLLOW
  bad([](SpotterConfig& c) { c.reserved = 1; });
#endif
}

TEST_CASE("spotter: one movement, one spot, due when its centred window is complete") {
  Spotter s;
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  Due due[4];
  const int n = Run(s, 500, [](std::uint32_t k) { return Person(Profile(k, 200, 60, 1.6F)); }, due, 4);
  REQUIRE(n == 1);
  const Spot& spot = due[0].spot;
  // The bump is symmetric about frame 229.5: the segment and its peak are around it.
  CHECK(spot.first > 200U);
  CHECK(spot.last < 260U);
  CHECK(spot.last - spot.first + 1U >= 12U);
  CHECK(spot.centre >= 227U);
  CHECK(spot.centre <= 232U);
  CHECK(spot.peak > 1.5F);
  CHECK(spot.peak <= 1.6F);
  CHECK(spot.due == spot.centre + kWindowFrames / 2U - 1U);
  CHECK(due[0].at == spot.due);
  CHECK(s.pending() == 0U);
  CHECK(!s.in_segment());
}

TEST_CASE("spotter: the midpoint option centres on the segment's middle") {
  SpotterConfig c;
  c.centre = SpotCentre::kMidpoint;
  Spotter s;
  REQUIRE(s.Init(c) == Status::kOk);
  // An asymmetric bump: fast up, held, slow down; the peak is early, the middle later.
  auto make = [](std::uint32_t k) {
    float e = 0.8F;
    if (k >= 200U && k < 210U) e = 0.8F + 0.08F * static_cast<float>(k - 200U);
    if (k >= 210U && k < 280U) e = 1.6F - 0.005F * static_cast<float>(k - 210U);
    return Person(e);
  };
  Due due[2];
  REQUIRE(Run(s, 500, make, due, 2) == 1);
  CHECK(due[0].spot.centre == due[0].spot.first + (due[0].spot.last - due[0].spot.first) / 2U);

  Spotter peak;
  REQUIRE(peak.Init(SpotterConfig{}) == Status::kOk);
  Due p[2];
  REQUIRE(Run(peak, 500, make, p, 2) == 1);
  CHECK(p[0].spot.centre < due[0].spot.centre);
  CHECK(p[0].spot.centre >= 206U);
  CHECK(p[0].spot.centre <= 214U);
}

TEST_CASE("spotter: fidgeting below min_frames is dropped, a long hold is split") {
  Spotter s;
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  Due due[8];
  CHECK(Run(s, 400, [](std::uint32_t k) { return Person(k >= 200U && k < 208U ? 1.8F : 0.8F); }, due, 8) == 0);

  SpotterConfig c;
  c.max_frames = 100;
  REQUIRE(s.Init(c) == Status::kOk);
  const int n = Run(s, 700, [](std::uint32_t k) { return Person(k >= 200U && k < 450U ? 1.5F : 0.8F); }, due, 8);
  REQUIRE(n == 3);  // 250 frames: 100 + 100 + 50
  CHECK(due[0].spot.last - due[0].spot.first + 1U == 100U);
  CHECK(due[1].spot.first == due[0].spot.last + 1U);
  CHECK(due[1].spot.last - due[1].spot.first + 1U == 100U);
  CHECK(due[2].spot.first == due[1].spot.last + 1U);
  for (int i = 0; i < n; ++i) CHECK(due[i].at == due[i].spot.due);
}

TEST_CASE("spotter: hysteresis, and the threshold is in torso lengths whatever the size or place") {
  // Hovering between close and open after a movement does not start a second one.
  auto hover = [](float size, float dx) {
    return [size, dx](std::uint32_t k) {
      float e = 0.8F;
      if (k >= 200U && k < 240U) e = 1.5F;
      if (k >= 240U && k < 300U) e = (k % 2U) != 0U ? 1.18F : 1.12F;  // inside (1.08, 1.2)
      return Person(e, size, dx);
    };
  };
  Due a[4];
  Due b[4];
  Spotter s;
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  const int na = Run(s, 600, hover(1.0F, 0.0F), a, 4);
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  const int nb = Run(s, 600, hover(1.4F, -0.7F), b, 4);  // a bigger person, elsewhere
  REQUIRE(na == 1);  // one segment, held open through the hover
  CHECK(a[0].spot.last >= 295U);
  REQUIRE(nb == na);
  CHECK(b[0].spot.first == a[0].spot.first);
  CHECK(b[0].spot.last == a[0].spot.last);
  CHECK(b[0].spot.centre == a[0].spot.centre);
}

TEST_CASE("spotter: a movement early in the stream is due with the first full window") {
  Spotter s;
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  Due due[2];
  REQUIRE(Run(s, 300, [](std::uint32_t k) { return Person(Profile(k, 20, 40, 1.6F)); }, due, 2) == 1);
  CHECK(due[0].spot.centre < kWindowFrames / 2U);
  CHECK(due[0].at == kWindowFrames - 1U);
}

TEST_CASE("spotter: refused frames change nothing and are not counted") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Spotter clean;
  Spotter dirty;
  REQUIRE(clean.Init(SpotterConfig{}) == Status::kOk);
  REQUIRE(dirty.Init(SpotterConfig{}) == Status::kOk);
  int refused = 0;
  int compared = 0;
  for (std::uint32_t k = 0; k < 600; ++k) {
    const SpotterFrame f = Person(Profile(k, 150, 50, 1.7F) + Profile(k, 350, 70, 1.4F) - 0.8F);
    if (k % 7U == 3U) {  // a bad frame before every seventh good one
      SpotterFrame bad = f;
      Status expected = Status::kNonFiniteInput;
      switch ((k / 7U) % 6U) {
        case 0: bad.hand[1] = nan; break;
        case 1: bad.hip_centre[2] = inf; break;
        case 2: bad.shoulder_centre[0] = 1e9F, expected = Status::kInputOutOfRange; break;
        case 3: bad.hand = Vec3::Zero(), expected = Status::kUntrackedFrame; break;
        case 4: bad.hip_centre = Vec3::Zero(), expected = Status::kUntrackedFrame; break;
        default: bad.shoulder_centre = bad.hip_centre, expected = Status::kInputOutOfRange; break;  // no torso
      }
      Spot spot;
      bool is_due = true;
      CHECK(dirty.Check(bad) == expected);
      CHECK(dirty.Push(bad, &spot, &is_due) == expected);
      CHECK(is_due);  // untouched
      ++refused;
    }
    Spot a;
    Spot b;
    bool da = false;
    bool db = false;
    REQUIRE(clean.Push(f, &a, &da) == Status::kOk);
    REQUIRE(dirty.Push(f, &b, &db) == Status::kOk);
    REQUIRE(da == db);
    CHECK(clean.extension() == dirty.extension());
    if (da) {
      ++compared;
      CHECK(a.first == b.first);
      CHECK(a.last == b.last);
      CHECK(a.centre == b.centre);
      CHECK(a.due == b.due);
      CHECK(a.peak == b.peak);
    }
  }
  CHECK(refused > 80);
  CHECK(compared == 2);
  CHECK(dirty.frames() == clean.frames());
}

TEST_CASE("PushLive: the engine's window is the spot's centred window") {
  auto engine = std::make_unique<GngEngine>();
  REQUIRE(engine->Init(EngineConfig{}, 1) == Status::kOk);
  Spotter s;
  REQUIRE(s.Init(SpotterConfig{}) == Status::kOk);
  Vec3 hand_at[600];
  int dues = 0;
  for (std::uint32_t k = 0; k < 600; ++k) {
    SpotterFrame f = Person(Profile(k, 300, 45, 1.6F));
    f.hand[2] += 0.001F * static_cast<float>(k);  // every frame distinct
    hand_at[k] = f.hand;
    if (k == 100U) {  // refused by the engine's tighter bound: neither takes it
      SpotterFrame far = f;
      far.hand[0] = 30.0F;
      Spot spot;
      bool is_due = false;
      CHECK(PushLive(*engine, s, far, &spot, &is_due) == Status::kInputOutOfRange);
      CHECK(s.frames() == 100U);
      CHECK(engine->window().at(engine->window().size() - 1U) == hand_at[99]);
    }
    Spot spot;
    bool is_due = false;
    REQUIRE(PushLive(*engine, s, f, &spot, &is_due) == Status::kOk);
    if (!is_due) continue;
    ++dues;
    REQUIRE(engine->window().full());
    CHECK(engine->window().at(kWindowFrames / 2U) == hand_at[spot.centre]);
    CHECK(engine->window().at(kWindowFrames - 1U) == hand_at[k]);
  }
  CHECK(dues == 1);
}

TEST_CASE("PushLive, body frame: the window holds the hand from the hip in torso lengths, wherever the person is") {
  EngineConfig config;
  config.descriptor.frame = DescriptorFrame::kBody;
  auto near = std::make_unique<GngEngine>();
  auto far = std::make_unique<GngEngine>();
  auto sensor = std::make_unique<GngEngine>();
  REQUIRE(near->Init(config, 1) == Status::kOk);
  REQUIRE(far->Init(config, 1) == Status::kOk);
  REQUIRE(sensor->Init(EngineConfig{}, 1) == Status::kOk);
  Spotter a;
  Spotter b;
  Spotter c;
  REQUIRE(a.Init(SpotterConfig{}) == Status::kOk);
  REQUIRE(b.Init(SpotterConfig{}) == Status::kOk);
  REQUIRE(c.Init(SpotterConfig{}) == Status::kOk);
  int differ = 0;
  for (std::uint32_t k = 0; k < 200; ++k) {
    const float e = Profile(k, 80, 45, 1.6F);
    Spot spot;
    bool due_a = false;
    bool due_b = false;
    bool due_c = false;
    // The same movement by a person 1.5 times the size, 2 m to the side.
    REQUIRE(PushLive(*near, a, Person(e), &spot, &due_a) == Status::kOk);
    REQUIRE(PushLive(*far, b, Person(e, 1.5F, 2.0F), &spot, &due_b) == Status::kOk);
    REQUIRE(PushLive(*sensor, c, Person(e, 1.5F, 2.0F), &spot, &due_c) == Status::kOk);
    differ += due_a == due_b ? 0 : 1;
    const Vec3 want = Vec3(0.6F, 0.8F, 0.0F) * e;  // Person(): hand = hip + (0.6, 0.8, 0) * torso * e
    differ += (near->window().at(near->window().size() - 1U) - want).norm() < 1e-5F ? 0 : 1;
    differ += (far->window().at(far->window().size() - 1U) - want).norm() < 1e-5F ? 0 : 1;
    differ += sensor->window().at(sensor->window().size() - 1U) == Person(e, 1.5F, 2.0F).hand ? 0 : 1;
  }
  CHECK(differ == 0);
  // A hand more than max_abs_coordinate_m torso lengths from the hip is refused by the engine
  // (here 25 torso lengths: 12.5 m, within the spotter's 20 m): neither takes it.
  SpotterFrame absurd = Person(1.0F);
  absurd.hand = absurd.hip_centre + Vec3(12.5F, 0.0F, 0.0F);
  const Vec3 last = near->window().at(near->window().size() - 1U);
  Spot spot;
  bool is_due = false;
  CHECK(PushLive(*near, a, absurd, &spot, &is_due) == Status::kInputOutOfRange);
  CHECK(a.frames() == 200U);
  CHECK(near->window().at(near->window().size() - 1U) == last);
  CHECK(PushLive(*sensor, c, absurd, &spot, &is_due) == Status::kOk);  // in sensor space it is 12.5 m: fine
  // The frame is part of the descriptor config: validated, hashed.
  config.descriptor.frame = static_cast<DescriptorFrame>(2);
  CHECK(config.Validate() == Status::kInvalidConfig);
}

TEST_CASE("RejectionThreshold: the nearest-rank quantile, scaled, bad input writes nothing") {
  float d_sq[10] = {81, 1, 64, 4, 49, 9, 36, 16, 25, 100};  // distances 1..10, shuffled
  float t = -1.0F;
  REQUIRE(RejectionThreshold(d_sq, 10, 0.9F, 1.0F, &t) == Status::kOk);
  CHECK(t == doctest::Approx(9.0F));
  REQUIRE(RejectionThreshold(d_sq, 10, 1.0F, 1.5F, &t) == Status::kOk);
  CHECK(t == doctest::Approx(15.0F));
  REQUIRE(RejectionThreshold(d_sq, 10, 0.01F, 1.0F, &t) == Status::kOk);
  CHECK(t == doctest::Approx(1.0F));
  for (std::size_t i = 1; i < 10; ++i) CHECK(d_sq[i - 1] <= d_sq[i]);

  t = -1.0F;
  CHECK(RejectionThreshold(d_sq, 0, 0.9F, 1.0F, &t) == Status::kInvalidConfig);
  CHECK(RejectionThreshold(d_sq, 10, 0.0F, 1.0F, &t) == Status::kInvalidConfig);
  CHECK(RejectionThreshold(d_sq, 10, 1.1F, 1.0F, &t) == Status::kInvalidConfig);
  CHECK(RejectionThreshold(d_sq, 10, 0.9F, 0.0F, &t) == Status::kInvalidConfig);
  d_sq[3] = std::numeric_limits<float>::quiet_NaN();
  CHECK(RejectionThreshold(d_sq, 10, 0.9F, 1.0F, &t) == Status::kNonFiniteInput);
  d_sq[3] = -1.0F;
  CHECK(RejectionThreshold(d_sq, 10, 0.9F, 1.0F, &t) == Status::kNonFiniteInput);
  CHECK(t == -1.0F);
}

TEST_CASE("IsUnknown: far from every node is unknown, near a node is not, an empty model knows nothing") {
  Rng rng;
  rng.Seed(3);
  auto model = std::make_unique<GngModel<8>>();
  const LearnerConfig learner{};
  REQUIRE(model->Init(GngConfig{}, learner, rng) == Status::kOk);
  const Descriptor a = Descriptor::Constant(0.2F);
  CHECK(IsUnknown(*model, a, 1.0F));
  CHECK(NearestDistanceSq(*model, a) < 0.0F);
  REQUIRE(model->Pretrain(a, learner, rng) == Status::kOk);
  REQUIRE(model->Pretrain(Descriptor::Constant(0.8F), learner, rng) == Status::kOk);
  Descriptor near = a;
  near[0] += 0.1F;
  CHECK(NearestDistanceSq(*model, near) == doctest::Approx(0.01F));
  CHECK(!IsUnknown(*model, near, 0.2F));
  CHECK(IsUnknown(*model, near, 0.05F));
  CHECK(IsUnknown(*model, Descriptor::Constant(0.5F), 0.2F));  // 0.3 * sqrt(20) from both
}

#if BECKON_WITH_FOLLOW
// --- SpotMode::kFollow (issue 22) -------------------------------------------------------------

SpotterConfig FollowConfig() {
  SpotterConfig c;
  c.mode = SpotMode::kFollow;
  return c;
}

// Both hands: the right one at `right` torso lengths from the hip, the left at `left`; `mirror`
// swaps the hands and negates x (a mirror image of the person).
SpotterFrame Body(float right, float left, bool mirror = false) {
  SpotterFrame f;
  f.hip_centre = Vec3(0.0F, 0.0F, 2.5F);
  f.shoulder_centre = Vec3(0.0F, 0.5F, 2.5F);
  Vec3 r = f.hip_centre + Vec3(0.6F, 0.8F, 0.0F) * (0.5F * right);
  Vec3 l = f.hip_centre + Vec3(-0.6F, 0.8F, 0.0F) * (0.5F * left);
  if (mirror) {
    r[0] = -r[0];
    l[0] = -l[0];
    std::swap(r, l);
  }
  f.hand_right = r;
  f.hand_left = l;
  f.hand = r;
  return f;
}

TEST_CASE("follow spotter: one movement of either hand, one spot, due when it has ended, describing it") {
  for (int hand = 0; hand < 2; ++hand) {
    CAPTURE(hand);
    Spotter s;
    REQUIRE(s.Init(FollowConfig()) == Status::kOk);
    Due d[4];
    auto bump = [hand](std::uint32_t k) {
      const float e = Profile(k, 100, 45, 1.6F);
      return hand == 0 ? Body(e, 0.8F) : Body(0.8F, e);
    };
    const int n = Run(s, 400, bump, d, 4);
    REQUIRE(n == 1);
    const Spot& spot = d[0].spot;
    CHECK(spot.due == d[0].at);             // decided at once, at the movement's end ...
    CHECK(spot.due >= 100U + 45U / 2U);     // ... after its peak ...
    CHECK(spot.due <= 100U + 45U + 12U);    // ... within a few frames of its end
    CHECK(spot.centre >= 100U + 15U);
    CHECK(spot.centre <= 100U + 35U);
    // The description starts lead_frames before the segment opened, early in the rise.
    CHECK(spot.first + FollowConfig().lead_frames <= 100U + 15U);
    CHECK(spot.first + FollowConfig().lead_frames >= 100U);
    CHECK(SpotFrames(spot) == spot.due - spot.first + 1U);
  }
}

TEST_CASE("follow spotter: thresholds follow the person: a small movement from a raised rest is spotted") {
  // Rest at 1.1 torso lengths (a person who keeps the hand forward), movements to 1.45 only: the
  // extension spotter's fixed 1.2 / 1.08 never closes (it only splits the stream at max_frames);
  // the follow spotter spots each of the three.
  auto small = [](std::uint32_t k) {
    float e = 1.1F;
    for (std::uint32_t start : {100U, 200U, 300U}) {
      if (k >= start && k < start + 45U) e = 1.1F + (Profile(k, start, 45, 1.15F) - 0.8F);
    }
    return Body(e, 0.8F);
  };
  Spotter follow;
  REQUIRE(follow.Init(FollowConfig()) == Status::kOk);
  Due d[8];
  CHECK(Run(follow, 420, small, d, 8) == 3);
  Spotter extension;
  REQUIRE(extension.Init(SpotterConfig{}) == Status::kOk);
  CHECK(Run(extension, 420, small, d, 8) < 3);
}

TEST_CASE("follow spotter: repetitions back to back, the arm held out between them, are each spotted") {
  // Out to 1.7, back only to 1.25 (held there, still), out again: no return to rest at 0.8.
  auto held = [](std::uint32_t k) {
    if (k < 100U) return Body(0.8F, 0.8F);
    const std::uint32_t r = (k - 100U) % 90U;  // 40 frames of movement, 50 held
    const float phase = r < 40U ? static_cast<float>(r) / 39.0F : 1.0F;
    const float from = k < 190U ? 0.8F : 1.25F;
    const float e = r < 20U ? from + (1.7F - from) * 0.5F * (1.0F - std::cos(3.14159265F * phase * 2.0F))
                            : 1.25F + (1.7F - 1.25F) * 0.5F * (1.0F - std::cos(3.14159265F * phase * 2.0F));
    return Body(e, 0.8F);
  };
  Spotter s;
  REQUIRE(s.Init(FollowConfig()) == Status::kOk);
  Due d[8];
  CHECK(Run(s, 100 + 4 * 90, held, d, 8) == 4);
}

TEST_CASE("follow spotter: a movement wound on without a fall is split at its valleys with split_share") {
  // Up to 1.7 torso lengths, then five circles between 1.7 and 1.25 (valleys at frames 130,
  // 160, 190, 220) without a fall back to rest (0.8), then down; the hand turns about the hip
  // all the while (wind it up), so it never stops and never falls back most of the way:
  // without split_share it is one movement.
  auto wound = [](std::uint32_t k) {
    float e = 0.8F;
    if (k >= 100U && k < 115U) e = 0.8F + 0.45F * (1.0F - std::cos(3.14159265F * static_cast<float>(k - 100U) / 15.0F));
    if (k >= 115U && k < 235U) e = 1.475F + 0.225F * std::cos(2.0F * 3.14159265F * static_cast<float>(k - 115U) / 30.0F);
    if (k >= 235U && k < 250U) e = 1.25F + 0.45F * std::cos(3.14159265F * static_cast<float>(k - 235U) / 15.0F);
    SpotterFrame f = Body(e, 0.8F);
    const float turn = k >= 100U && k < 250U ? 0.2F * static_cast<float>(k - 100U) : 0.0F;
    f.hand_right = f.hip_centre + Vec3(0.6F, 0.8F * std::cos(turn), 0.8F * std::sin(turn)) * (0.5F * e);
    f.hand = f.hand_right;
    return f;
  };
  Spotter whole;
  REQUIRE(whole.Init(FollowConfig()) == Status::kOk);
  Due d[8];
  CHECK(Run(whole, 400, wound, d, 8) == 1);
  SpotterConfig c = FollowConfig();
  c.split_share = 0.3F;
  Spotter split;
  REQUIRE(split.Init(c) == Status::kOk);
  REQUIRE(Run(split, 400, wound, d, 8) == 5);
  for (std::uint32_t i = 0; i < 4U; ++i) {
    CAPTURE(i);
    const std::uint32_t valley = 130U + 30U * i;
    // One spot per circle, decided within half a circle of its valley: the first when the
    // next circle rose out of the valley (the split), the later ones measured from their own
    // valley, so they end when they fall back to the next one.
    CHECK(d[i].at == d[i].spot.due);
    CHECK(d[i].spot.due + 15U > valley);
    CHECK(d[i].spot.due < valley + 15U);
    CHECK(d[i].spot.last <= d[i].spot.due);
    // The next repetition opens at this valley (its description starts lead_frames before).
    const std::uint32_t opened = d[i + 1U].spot.first + c.lead_frames;
    CHECK(opened + 15U > valley);
    CHECK(opened < valley + 15U);
  }
  CHECK(d[0].spot.last < d[0].spot.due);  // the split: that segment ended at the valley, earlier
  CHECK(d[4].spot.due >= 235U);          // the last one ends with the fall
  // A shallower winding than the share asks for is not split.
  c.split_share = 0.6F;
  REQUIRE(split.Init(c) == Status::kOk);
  CHECK(Run(split, 400, wound, d, 8) == 1);
}

TEST_CASE("follow spotter: settle_frames delays a movement that fell back, not one held at its peak") {
  auto bump = [](std::uint32_t k) { return Body(Profile(k, 100, 45, 1.6F), 0.8F); };
  // Out to 1.6 in 20 frames and held there, still (push right's hold), back down at 200.
  auto hold = [](std::uint32_t k) {
    float e = 0.8F;
    if (k >= 100U && k < 120U) e = 0.8F + 0.4F * (1.0F - std::cos(3.14159265F * static_cast<float>(k - 100U) / 20.0F));
    if (k >= 120U && k < 200U) e = 1.6F;
    return Body(e, 0.8F);
  };
  SpotterConfig c = FollowConfig();
  Spotter now;
  REQUIRE(now.Init(c) == Status::kOk);
  c.settle_frames = 6;
  Spotter later;
  REQUIRE(later.Init(c) == Status::kOk);
  Due a[4];
  Due b[4];
  REQUIRE(Run(now, 400, bump, a, 4) == 1);
  REQUIRE(Run(later, 400, bump, b, 4) == 1);
  CHECK(b[0].spot.due == a[0].spot.due + 6U);  // the same segment, decided 6 frames later
  CHECK(b[0].at == b[0].spot.due);
  CHECK(b[0].spot.first == a[0].spot.first);
  CHECK(b[0].spot.centre == a[0].spot.centre);
  REQUIRE(now.Init(FollowConfig()) == Status::kOk);
  REQUIRE(later.Init(c) == Status::kOk);
  REQUIRE(Run(now, 400, hold, a, 4) >= 1);
  REQUIRE(Run(later, 400, hold, b, 4) >= 1);
  CHECK(a[0].spot.due < 200U);  // ended by the hold, before the arm came down ...
  CHECK(b[0].spot.due == a[0].spot.due);  // ... which does not wait
}

TEST_CASE("follow spotter: a mirrored person gives the same spots, bit for bit") {
  Spotter a;
  Spotter b;
  REQUIRE(a.Init(FollowConfig()) == Status::kOk);
  REQUIRE(b.Init(FollowConfig()) == Status::kOk);
  int spots = 0;
  for (std::uint32_t k = 0; k < 600; ++k) {
    const float r = Profile(k, 100, 45, 1.6F) + Profile(k, 400, 60, 1.3F) - 0.8F;
    const float l = Profile(k, 250, 50, 1.5F);
    Spot sa;
    Spot sb;
    bool da = false;
    bool db = false;
    REQUIRE(a.Push(Body(r, l), &sa, &da) == Status::kOk);
    REQUIRE(b.Push(Body(r, l, true), &sb, &db) == Status::kOk);
    REQUIRE(da == db);
    CHECK(a.extension() == b.extension());
    if (!da) continue;
    ++spots;
    CHECK(sa.first == sb.first);
    CHECK(sa.due == sb.due);
    CHECK(sa.centre == sb.centre);
    CHECK(sa.peak == sb.peak);
  }
  CHECK(spots == 3);
}

TEST_CASE("follow spotter: one hand may be untracked, not both; bad frames change nothing; config checked") {
  Spotter s;
  REQUIRE(s.Init(FollowConfig()) == Status::kOk);
  SpotterFrame f = Body(0.8F, 0.8F);
  Spot spot;
  bool due = false;
  SpotterFrame one = f;
  one.hand_left = Vec3::Zero();
  CHECK(s.Push(one, &spot, &due) == Status::kOk);
  SpotterFrame none = one;
  none.hand_right = Vec3::Zero();
  CHECK(s.Push(none, &spot, &due) == Status::kUntrackedFrame);
  SpotterFrame far = f;
  far.hand_left = Vec3(100.0F, 0.0F, 0.0F);
  CHECK(s.Push(far, &spot, &due) == Status::kInputOutOfRange);
  SpotterFrame nan = f;
  nan.hand_right[1] = std::numeric_limits<float>::quiet_NaN();
  CHECK(s.Push(nan, &spot, &due) == Status::kNonFiniteInput);
  CHECK(s.frames() == 1U);
  auto bad = [](auto change) {
    SpotterConfig c = FollowConfig();
    change(c);
    Spotter t;
    CHECK(t.Init(c) == Status::kInvalidConfig);
  };
  bad([](SpotterConfig& c) { c.mode = static_cast<SpotMode>(9); });
  bad([](SpotterConfig& c) { c.rise_min = 0.0F; });
  bad([](SpotterConfig& c) { c.rise_share = 1.5F; });
  bad([](SpotterConfig& c) { c.end_share = 0.0F; });
  bad([](SpotterConfig& c) { c.stop_share = -0.1F; });
  bad([](SpotterConfig& c) { c.still_speed = std::numeric_limits<float>::infinity(); });
  bad([](SpotterConfig& c) { c.range_start = 0.0F; });
  bad([](SpotterConfig& c) { c.still_frames = 0; });
  bad([](SpotterConfig& c) { c.hold_frames = kWindowFrames + 1U; });
  bad([](SpotterConfig& c) { c.lead_frames = kWindowFrames + 1U; });
  bad([](SpotterConfig& c) { c.reserved = 2; });
  bad([](SpotterConfig& c) { c.split_share = 1.5F; });
  bad([](SpotterConfig& c) { c.split_share = -0.1F; });
  bad([](SpotterConfig& c) { c.split_share = std::numeric_limits<float>::quiet_NaN(); });
  bad([](SpotterConfig& c) { c.settle_frames = kWindowFrames + 1U; });
  bad([](SpotterConfig& c) { c.reserved2 = 1; });
}

#else
TEST_CASE("follow spotter: not compiled in (BECKON_WITH_FOLLOW=0), a kFollow config is refused") {
  SpotterConfig c;
  c.mode = SpotMode::kFollow;
  Spotter s;
  CHECK(s.Init(c) == Status::kInvalidConfig);
}
#endif  // BECKON_WITH_FOLLOW

}  // namespace
}  // namespace beckon
