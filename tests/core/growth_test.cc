// GngGrowth (gng.h, models.h): the GNG that goes on learning while a person teaches keeps what
// was taught. Inputs come from clusters far apart (gestures); the first is taught, then
// another is performed and rewarded at random.
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>

#include "beckon/engine.h"
#include "beckon/models.h"
#include "test_support.h"

namespace beckon {
namespace {

constexpr std::size_t kNodes = 16;
using GrowEngine = Engine<GngModel<kNodes>>;

// A point of cluster c (centre 0.15 + 0.35 c on every component), spread +-0.03.
Descriptor Near(int c, Rng& rng) {
  Descriptor x;
  for (int k = 0; k < x.size(); ++k) x[k] = 0.15F + 0.35F * static_cast<float>(c) + rng.Uniform(-0.03F, 0.03F);
  return x;
}

EngineConfig GrowthConfig(GngGrowth growth) {
  EngineConfig c = test::UnitEngineConfig();
  c.gng.lambda = 5;  // the pool fills during pretraining
  c.gng.growth = growth;
  return c;
}

// Pretrains on cluster 0 until the pool is full, then says "done" to `taught` decisions on it.
void PretrainAndTeach(GrowEngine& e, Rng& rng, int taught) {
  for (int i = 0; i < 400; ++i) REQUIRE(e.Pretrain(Near(0, rng)) == Status::kOk);
  REQUIRE(e.model().size() == kNodes);
  for (int i = 0; i < taught; ++i) {
    Decision d;
    REQUIRE(e.DecideOn(Near(0, rng), &d) == Status::kOk);
    REQUIRE(e.Reward(Reward::kDone) == Status::kOk);
  }
}

// The invariants of a GNG through growth.
void CheckNetwork(const GngModel<kNodes>& m) {
  const Gng<kNodes>& g = m.gng();
  std::size_t alive = 0;
  for (std::size_t i = 0; i < kNodes; ++i) {
    if (!g.alive(i)) continue;
    ++alive;
    const Descriptor w = g.weight(i);
    for (int k = 0; k < w.size(); ++k) REQUIRE(std::isfinite(w[k]));
    REQUIRE(std::isfinite(g.error(i)));
    for (std::size_t j = 0; j < kNodes; ++j) {
      if (j == i) continue;
      REQUIRE(g.connected(i, j) == g.connected(j, i));
      REQUIRE(g.adjacent(i, j) == g.connected(i, j));
      if (g.connected(i, j)) REQUIRE(g.alive(j));
    }
  }
  REQUIRE(alive == g.size());
  REQUIRE(g.size() <= kNodes);
}

TEST_CASE("GNG growth: another gesture never changes a taught node's action, weight or life") {
  for (GngGrowth growth : {GngGrowth::kProtect, GngGrowth::kGrow}) {
    CAPTURE(static_cast<int>(growth));
    static GrowEngine e;
    REQUIRE(e.Init(GrowthConfig(growth), 3) == Status::kOk);
    Rng rng(4);
    PretrainAndTeach(e, rng, 6);
    bool trained[kNodes] = {};
    Pose pose[kNodes];
    Descriptor weight[kNodes];
    std::size_t n_trained = 0;
    for (std::size_t i = 0; i < kNodes; ++i) {
      trained[i] = e.model().alive(i) && e.model().actions().trained(i);
      pose[i] = e.model().actions().pose(i);
      weight[i] = e.model().gng().weight(i);
      n_trained += trained[i] ? 1U : 0U;
    }
    REQUIRE(n_trained >= 2);
    // Cluster 2, far from every node, rewarded at random (the paper learner: a "bad" on a
    // trained node changes nothing there either, so only movement and removal could).
    Rng rewards(5);
    for (int i = 0; i < 300; ++i) {
      Decision d;
      REQUIRE(e.DecideOn(Near(2, rng), &d) == Status::kOk);
      const Reward r = static_cast<Reward>(static_cast<int>(rewards.Below(3)) - 1);
      REQUIRE(e.Reward(r) == Status::kOk);
      CheckNetwork(e.model());
      for (std::size_t t = 0; t < kNodes; ++t) {
        if (!trained[t]) continue;
        REQUIRE(e.model().alive(t));
        REQUIRE(e.model().actions().trained(t));
        REQUIRE(e.model().actions().pose(t).x == pose[t].x);
        REQUIRE(e.model().actions().pose(t).y == pose[t].y);
        REQUIRE(e.model().actions().pose(t).theta == pose[t].theta);
        REQUIRE(e.model().gng().weight(t) == weight[t]);
      }
    }
  }
}

TEST_CASE("GNG growth: a performance far from every node gets its own node, which takes the reward") {
  static GrowEngine e;
  REQUIRE(e.Init(GrowthConfig(GngGrowth::kGrow), 6) == Status::kOk);
  Rng rng(7);
  PretrainAndTeach(e, rng, 6);
  const Descriptor far = Near(2, rng);
  Decision d;
  REQUIRE(e.DecideOn(far, &d) == Status::kOk);
  const Pose s1_pose = e.model().actions().pose(d.node);
  const Reward s1_reward = e.model().actions().reward(d.node);
  REQUIRE(e.Reward(Reward::kBad) == Status::kOk);
  CHECK(e.model().size() == kNodes);  // the full pool made room
  const NodeIndex own = e.model().Reference(far);
  REQUIRE(own != kNoNode);
  CHECK(own != d.node);
  CHECK(e.model().gng().weight(own) == far);
  CHECK(e.model().gng().connected(own, d.node));
  // s1 is as it was; the new node answered the "bad".
  CHECK(e.model().actions().pose(d.node).x == s1_pose.x);
  CHECK(e.model().actions().reward(d.node) == s1_reward);
  CHECK(e.model().actions().reward(own) != Reward::kDone);
  CheckNetwork(e.model());

  // Without growth the same performance moves its nearest node instead.
  static GrowEngine paper;
  REQUIRE(paper.Init(GrowthConfig(GngGrowth::kNone), 6) == Status::kOk);
  Rng rng2(7);
  PretrainAndTeach(paper, rng2, 6);
  REQUIRE(paper.DecideOn(Near(2, rng2), &d) == Status::kOk);
  const Descriptor w = paper.model().gng().weight(d.node);
  REQUIRE(paper.Reward(Reward::kBad) == Status::kOk);
  CHECK(paper.model().gng().weight(d.node) != w);
}

TEST_CASE("GNG growth: the config refuses an unknown growth") {
  GngConfig c;
  c.growth = static_cast<GngGrowth>(3);
  CHECK(c.Validate() == Status::kInvalidConfig);
  c.growth = GngGrowth::kGrow;
  CHECK(c.Validate() == Status::kOk);
}

}  // namespace
}  // namespace beckon
