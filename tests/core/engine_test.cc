// The engine: push / decide / reward with both learners, determinism, and bad input that
// changes nothing.
#include <doctest/doctest.h>

#include <climits>
#include <cmath>
#include <cstring>
#include <limits>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/teacher.h"
#include "test_support.h"

namespace beckon {
namespace {

// A synthetic arm gesture of type g: a loop, a push, or a zigzag in front of the sensor.
Vec3 GestureFrame(std::size_t g, int t, Rng& rng) {
  const float u = static_cast<float>(t) / 149.0F;
  const float noise = 0.003F;
  Vec3 p;
  switch (g) {
    case 0: p = Vec3(0.2F * std::cos(6.0F * u), 0.2F * std::sin(6.0F * u), 2.0F); break;
    case 1: p = Vec3(0.1F, 0.3F * u, 2.0F - 0.4F * u * (1.0F - u)); break;
    default: p = Vec3(0.3F * u, 0.1F * std::fabs(std::sin(15.0F * u)), 1.8F); break;
  }
  for (int a = 0; a < 3; ++a) p[a] += rng.Uniform(-noise, noise);
  return p;
}

EngineConfig GestureConfig() {
  EngineConfig c;
  for (int a = 0; a < 3; ++a) {
    c.descriptor.ranges.coord_min[a] = -0.5F;
    c.descriptor.ranges.coord_max[a] = 2.5F;
  }
  c.descriptor.ranges.frame_min = 0.0F;
  c.descriptor.ranges.frame_max = 149.0F;
  return c;
}

// Performs one gesture and rewards it with the goal teacher; returns the decision.
template <class E>
Decision PerformAndTeach(E& engine, std::size_t g, Rng& data_rng) {
  for (int t = 0; t < 150; ++t) CHECK(engine.PushFrame(GestureFrame(g, t, data_rng)) == Status::kOk);
  Decision d;
  CHECK(engine.Decide(&d) == Status::kOk);
  const Reward r = GoalReward(d, kTableIGoals[g], engine.config().learner.step_len);
  CHECK(engine.Reward(r) == Status::kOk);
  return d;
}

template <class E>
bool SameBytes(const E& a, const E& b) {
  return std::memcmp(&a, &b, sizeof(E)) == 0;
}

// The same learned state (the model image: config, PRNG, GNG, actions, clock). Not the bytes:
// the descriptor scratch keeps leftovers of earlier calls.
bool SameImage(const GngEngine& a, const GngEngine& b) {
  static std::uint8_t image_a[ModelImageCapacity<GngModel<kMaxNodes>>()];
  static std::uint8_t image_b[sizeof image_a];
  std::size_t size_a = 0;
  std::size_t size_b = 0;
  REQUIRE(SaveModelImage(a, image_a, sizeof image_a, &size_a) == Status::kOk);
  REQUIRE(SaveModelImage(b, image_b, sizeof image_b, &size_b) == Status::kOk);
  return size_a == size_b && std::memcmp(image_a, image_b, size_a) == 0;
}

static GngEngine g_engine_a;
static GngEngine g_engine_b;
static unsigned char g_snapshot[sizeof(GngEngine)];

TEST_CASE("engine: the same seed and input give byte-identical state, another seed does not") {
  REQUIRE(g_engine_a.Init(GestureConfig(), 1234) == Status::kOk);
  REQUIRE(g_engine_b.Init(GestureConfig(), 1234) == Status::kOk);
  Rng data_a(99);
  Rng data_b(99);
  for (int i = 0; i < 300; ++i) {
    (void)PerformAndTeach(g_engine_a, static_cast<std::size_t>(i % 3), data_a);
    (void)PerformAndTeach(g_engine_b, static_cast<std::size_t>(i % 3), data_b);
  }
  CHECK(g_engine_a.model().size() >= 2);
  CHECK(SameBytes(g_engine_a, g_engine_b));

  REQUIRE(g_engine_b.Init(GestureConfig(), 4321) == Status::kOk);
  Rng data_c(99);
  for (int i = 0; i < 300; ++i) (void)PerformAndTeach(g_engine_b, static_cast<std::size_t>(i % 3), data_c);
  CHECK_FALSE(SameBytes(g_engine_a, g_engine_b));
}

TEST_CASE("engine: Init after learning leaves what a fresh engine's Init leaves, the reward clock too") {
  static GngEngine fresh;
  GngEngine& e = g_engine_a;
  REQUIRE(e.Init(GestureConfig(), 9) == Status::kOk);
  Rng data(4);
  for (int i = 0; i < 30; ++i) (void)PerformAndTeach(e, static_cast<std::size_t>(i % 3), data);
  REQUIRE(e.model().actions().clock() > 0U);
  REQUIRE(e.Init(GestureConfig(), 9) == Status::kOk);
  REQUIRE(fresh.Init(GestureConfig(), 9) == Status::kOk);
  CHECK(e.model().actions().clock() == 0U);
  CHECK(SameImage(e, fresh));
}

TEST_CASE("engine: every bad input returns its own error and leaves every byte as it was") {
  GngEngine& e = g_engine_a;
  REQUIRE(e.Init(GestureConfig(), 5) == Status::kOk);
  auto snapshot = [&] { std::memcpy(g_snapshot, &e, sizeof(GngEngine)); };
  auto unchanged = [&] { return std::memcmp(g_snapshot, &e, sizeof(GngEngine)) == 0; };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Decision d;

  // An empty engine: no window, no decision.
  snapshot();
  CHECK(e.Decide(&d) == Status::kWindowNotFull);
  CHECK(unchanged());
  CHECK(e.Reward(Reward::kGood) == Status::kNoPendingDecision);
  CHECK(unchanged());

  // A partly filled window, then a learned model with a pending decision.
  Rng data(3);
  for (int i = 0; i < 30; ++i) (void)PerformAndTeach(e, static_cast<std::size_t>(i % 3), data);
  for (int t = 0; t < 149; ++t) REQUIRE(e.PushFrame(GestureFrame(0, t, data)) == Status::kOk);
  REQUIRE(e.PushFrame(GestureFrame(0, 149, data)) == Status::kOk);
  REQUIRE(e.Decide(&d) == Status::kOk);
  snapshot();
  CHECK(e.PushFrame(Vec3(nan, 0.0F, 2.0F)) == Status::kNonFiniteInput);
  CHECK(e.PushFrame(Vec3(0.0F, inf, 2.0F)) == Status::kNonFiniteInput);
  CHECK(e.PushFrame(Vec3(0.0F, 0.0F, -inf)) == Status::kNonFiniteInput);
  CHECK(e.PushFrame(Vec3(1e9F, 0.0F, 2.0F)) == Status::kInputOutOfRange);
  CHECK(e.PushFrame(Vec3(0.0F, -21.0F, 2.0F)) == Status::kInputOutOfRange);
  CHECK(e.Reward(Reward::kUnset) == Status::kRewardOutOfRange);
  CHECK(e.Reward(static_cast<Reward>(5)) == Status::kRewardOutOfRange);  // a byte cast from outside
  CHECK(e.Reward(static_cast<Reward>(-2)) == Status::kRewardOutOfRange);
  Descriptor bad = Descriptor::Constant(0.5F);
  bad[7] = nan;
  CHECK(e.DecideOn(bad, &d) == Status::kNonFiniteInput);
  CHECK(e.Pretrain(bad) == Status::kNonFiniteInput);
  bad[7] = 1e7F;
  CHECK(e.DecideOn(bad, &d) == Status::kInputOutOfRange);
  EngineConfig bad_config = GestureConfig();
  bad_config.gng.lambda = 0;
  CHECK(e.Init(bad_config, 1) == Status::kInvalidConfig);
  bad_config = GestureConfig();
  bad_config.learner.delta_max_rad = -1.0F;
  CHECK(e.Init(bad_config, 1) == Status::kInvalidConfig);
  bad_config = GestureConfig();
  bad_config.descriptor.ranges.frame_max = nan;
  CHECK(e.Init(bad_config, 1) == Status::kInvalidConfig);
  CHECK(unchanged());
  CHECK(e.has_pending());

  // The pending decision is still there to reward; afterwards a second reward is refused.
  CHECK(e.Reward(Reward::kDone) == Status::kOk);
  snapshot();
  CHECK(e.Reward(Reward::kGood) == Status::kNoPendingDecision);
  CHECK(unchanged());
}

TEST_CASE("engine: PretrainOnWindow is Describe then Pretrain through the engine's own window, a short window changes nothing") {
  GngEngine& a = g_engine_a;
  GngEngine& b = g_engine_b;
  REQUIRE(a.Init(GestureConfig(), 77) == Status::kOk);
  REQUIRE(b.Init(GestureConfig(), 77) == Status::kOk);
  Rng data_a(5);
  Rng data_b(5);
  Descriptor raw;
  int unscaled_differs = 0;
  for (int i = 0; i < 240; ++i) {  // past two lambda = 100 insertions
    const auto g = static_cast<std::size_t>(i % 3);
    for (int t = 0; t < 150; ++t) {
      REQUIRE(a.PushFrame(GestureFrame(g, t, data_a)) == Status::kOk);
      REQUIRE(b.PushFrame(GestureFrame(g, t, data_b)) == Status::kOk);
    }
    REQUIRE(a.PretrainOnWindow() == Status::kOk);
    Descriptor xi;
    REQUIRE(b.DescribeUnscaled(&raw) == Status::kOk);
    REQUIRE(b.Describe(&xi) == Status::kOk);
    unscaled_differs += xi == ScaleDescriptor(raw, b.config().descriptor) ? 0 : 1;
    REQUIRE(b.Pretrain(xi) == Status::kOk);
  }
  CHECK(unscaled_differs == 0);
  CHECK(a.model().size() >= 3);
  CHECK(SameImage(a, b));

  // One frame short of a window: both refuse, and not a byte changes (not even the scratch).
  REQUIRE(a.Init(GestureConfig(), 77) == Status::kOk);
  for (int t = 0; t < 149; ++t) REQUIRE(a.PushFrame(GestureFrame(0, t, data_a)) == Status::kOk);
  std::memcpy(g_snapshot, &a, sizeof(GngEngine));
  CHECK(a.PretrainOnWindow() == Status::kWindowNotFull);
  CHECK(a.DescribeUnscaled(&raw) == Status::kWindowNotFull);
  CHECK(std::memcmp(g_snapshot, &a, sizeof(GngEngine)) == 0);
}

TEST_CASE("engine: SetRadius after pretraining learns as an engine configured with that radius, a bad radius changes nothing") {
  GngEngine& own = g_engine_a;   // Init with the radius
  GngEngine& later = g_engine_b;  // Init with the default, SetRadius after pretraining
  std::uint32_t decisions[kRadiusCount] = {};  // a digest of each radius's decisions
  for (Radius radius : {Radius::kSmall, Radius::kMedium, Radius::kLarge}) {
    EngineConfig config = GestureConfig();
    config.learner.radius = radius;
    REQUIRE(own.Init(config, 21) == Status::kOk);
    REQUIRE(later.Init(GestureConfig(), 21) == Status::kOk);
    Rng data_own(8);
    Rng data_later(8);
    for (int i = 0; i < 240; ++i) {  // past two lambda = 100 insertions
      const auto g = static_cast<std::size_t>(i % 3);
      for (int t = 0; t < 150; ++t) {
        REQUIRE(own.PushFrame(GestureFrame(g, t, data_own)) == Status::kOk);
        REQUIRE(later.PushFrame(GestureFrame(g, t, data_later)) == Status::kOk);
      }
      REQUIRE(own.PretrainOnWindow() == Status::kOk);
      REQUIRE(later.PretrainOnWindow() == Status::kOk);
    }
    REQUIRE(later.SetRadius(radius) == Status::kOk);
    CHECK(later.config().learner.radius == radius);
    CHECK(SameImage(own, later));
    int mismatches = 0;
    auto& digest = decisions[static_cast<std::size_t>(radius)];
    for (int i = 0; i < 60; ++i) {
      const Decision a = PerformAndTeach(own, static_cast<std::size_t>(i % 3), data_own);
      const Decision b = PerformAndTeach(later, static_cast<std::size_t>(i % 3), data_later);
      mismatches += std::memcmp(&a, &b, sizeof a) == 0 ? 0 : 1;
      std::uint32_t bits = 0;
      std::memcpy(&bits, &a.action.x, sizeof bits);
      digest = digest * 31U + bits + a.source;
    }
    CHECK(mismatches == 0);
    CHECK(SameImage(own, later));
  }
  // The radius matters to these decisions, so the checks above would see one that was ignored.
  CHECK(decisions[0] != decisions[2]);

  std::memcpy(g_snapshot, &later, sizeof(GngEngine));
  CHECK(later.SetRadius(static_cast<Radius>(kRadiusCount)) == Status::kInvalidConfig);
  CHECK(later.SetRadius(static_cast<Radius>(255)) == Status::kInvalidConfig);
  CHECK(std::memcmp(g_snapshot, &later, sizeof(GngEngine)) == 0);
}

TEST_CASE("RewardFromInt: -1, 0 and +1 are bad, done and good, any other number is refused and writes nothing") {
  Reward r = Reward::kUnset;
  CHECK(RewardFromInt(-1, &r) == Status::kOk);
  CHECK(r == Reward::kBad);
  CHECK(RewardFromInt(0, &r) == Status::kOk);
  CHECK(r == Reward::kDone);
  CHECK(RewardFromInt(1, &r) == Status::kOk);
  CHECK(r == Reward::kGood);
  for (int bad : {2, -2, 100, INT_MAX, INT_MIN}) {
    r = Reward::kUnset;
    CHECK(RewardFromInt(bad, &r) == Status::kRewardOutOfRange);
    CHECK(r == Reward::kUnset);
  }
}

TEST_CASE("engine: decide returns the reference node and an action one step from its base") {
  GngEngine& e = g_engine_a;
  REQUIRE(e.Init(GestureConfig(), 77) == Status::kOk);
  Rng data(8);
  for (int i = 0; i < 60; ++i) {
    const Decision d = PerformAndTeach(e, static_cast<std::size_t>(i % 3), data);
    CHECK(e.model().alive(d.node));
    if (d.branch != Branch::kTrained) {
      CHECK(std::hypot(d.action.x - d.base.x, d.action.y - d.base.y) == doctest::Approx(0.1F));
    }
    // After the reward the node holds the performed action (unless trained before).
    CHECK(e.model().actions().pose(d.node).x == d.action.x);
  }
}

TEST_CASE("engine: the kNN learner behind the same engine API") {
  static KnnEngine knn;
  REQUIRE(knn.Init(test::UnitEngineConfig(), 3) == Status::kOk);
  Decision d;
  CHECK(knn.DecideOn(Descriptor::Constant(0.5F), &d) == Status::kEmptyModel);
  Rng rng(6);
  Descriptor exemplars[3];
  for (auto& x : exemplars) x = test::UniformDescriptor(rng);
  for (int i = 0; i < 300; ++i) {
    REQUIRE(knn.Pretrain(test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3))) == Status::kOk);
  }
  CHECK(knn.model().size() == 300);
  const test::EpochErrors e = test::TeachEpochs(knn, rng, exemplars, 60, 90);
  CHECK(e.first > 5.0F);          // starts about |(3.95, 3.95)| = 5.59 from every goal
  CHECK(e.last < e.first - 0.5F);  // and learns
  // Full memory: Pretrain is refused and nothing changes.
  static KnnModel<2> tiny;
  LearnerConfig lc;
  REQUIRE(tiny.Init(GngConfig{}, lc, rng) == Status::kOk);
  REQUIRE(tiny.Pretrain(Descriptor::Zero(), lc, rng) == Status::kOk);
  REQUIRE(tiny.Pretrain(Descriptor::Ones(), lc, rng) == Status::kOk);
  CHECK(tiny.Pretrain(Descriptor::Ones(), lc, rng) == Status::kCapacityExhausted);
  CHECK(tiny.size() == 2);
}

TEST_CASE("engine: kNN decisions with a kept neighbourhood are identical to full searches") {
  static KnnEngine searched;
  static KnnEngine kept;
  REQUIRE(searched.Init(test::UnitEngineConfig(), 8) == Status::kOk);
  REQUIRE(kept.Init(test::UnitEngineConfig(), 8) == Status::kOk);
  Rng rng(10);
  Descriptor exemplars[3];
  for (auto& x : exemplars) x = test::UniformDescriptor(rng);
  static Descriptor samples[60];
  for (int i = 0; i < 60; ++i) samples[i] = test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3));
  for (int i = 0; i < 40; ++i) {
    REQUIRE(searched.Pretrain(samples[i]) == Status::kOk);
    REQUIRE(kept.Pretrain(samples[i]) == Status::kOk);
  }
  static NodeIndex nb[60][kMaxK];
  static std::size_t nb_count[60];
  for (int i = 0; i < 60; ++i) nb_count[i] = kept.model().Neighbours(samples[i], kept.config().learner, nb[i]);
  int mismatches = 0;
  for (int epoch = 0; epoch < 30; ++epoch) {
    for (int i = 0; i < 60; ++i) {
      const Goal& goal = kTableIGoals[i % 3];
      Decision a;
      Decision b;
      REQUIRE(searched.DecideOn(samples[i], &a) == Status::kOk);
      REQUIRE(kept.DecideOnNeighbourhood(samples[i], nb[i], nb_count[i], &b) == Status::kOk);
      mismatches += std::memcmp(&a, &b, sizeof a) == 0 ? 0 : 1;
      REQUIRE(searched.Reward(GoalReward(a, goal, 0.1F)) == Status::kOk);
      REQUIRE(kept.Reward(GoalReward(b, goal, 0.1F)) == Status::kOk);
    }
  }
  CHECK(mismatches == 0);
  CHECK(SameBytes(searched, kept));
  // A bad list is refused and changes nothing.
  static unsigned char before[sizeof(KnnEngine)];
  std::memcpy(before, &kept, sizeof kept);
  Decision d;
  const NodeIndex stranger[] = {41};  // only 40 entries are stored
  CHECK(kept.DecideOnNeighbourhood(samples[0], stranger, 1, &d) == Status::kInputOutOfRange);
  CHECK(kept.DecideOnNeighbourhood(samples[0], nb[0], 0, &d) == Status::kEmptyModel);
  CHECK(kept.DecideOnNeighbourhood(samples[0], nb[0], kMaxK + 1, &d) == Status::kInputOutOfRange);
  CHECK(std::memcmp(before, &kept, sizeof kept) == 0);
}

TEST_CASE("engine: a pending decision is replaced by the next decide and dropped by pretrain") {
  GngEngine& e = g_engine_a;
  REQUIRE(e.Init(test::UnitEngineConfig(), 1) == Status::kOk);
  Decision d;
  REQUIRE(e.DecideOn(Descriptor::Constant(0.2F), &d) == Status::kOk);  // seeds node 0
  CHECK(e.model().size() == 1);
  REQUIRE(e.DecideOn(Descriptor::Constant(0.8F), &d) == Status::kOk);  // seeds node 1
  CHECK(e.model().size() == 2);
  CHECK(d.node == 1);
  REQUIRE(e.Pretrain(Descriptor::Constant(0.5F)) == Status::kOk);
  CHECK_FALSE(e.has_pending());
  CHECK(e.Reward(Reward::kGood) == Status::kNoPendingDecision);
}

}  // namespace
}  // namespace beckon
