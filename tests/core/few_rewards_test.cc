// Beyond the paper (algorithm.md §3, extension): the monotone rule and the few-reward options,
// each on a small network, with expected values worked out by hand from the definitions.
// Runs on the host and on the target.
#include <doctest/doctest.h>

#include <cmath>

#include "beckon/actions.h"
#include "beckon/engine.h"
#include "beckon/math.h"
#include "beckon/models.h"
#include "beckon/teacher.h"
#include "test_support.h"

namespace beckon {
namespace {

constexpr float kDeg = 0.017453292F;

LearnerConfig Monotone() {
  LearnerConfig c;
  c.rule = UpdateRule::kMonotone;
  return c;
}

Decision ProposeAlone(ActionTable<4>& t, NodeIndex s, const LearnerConfig& c, Rng& rng,
                      const actions::ClusterHint& hint = {}) {
  const NodeIndex self[] = {s};
  return actions::Propose(t.view(), s, self, 1, hint, c, rng);
}

// A table of four fresh entries under c whose entry 1 is trained at (3, 4).
ActionTable<4> WithNodeOneTrained(const LearnerConfig& c, Rng& rng) {
  ActionTable<4> t;
  for (std::size_t i = 0; i < 4; ++i) actions::ResetEntry(t.view(), i, c, rng);
  Decision trained;
  trained.node = 1;
  trained.branch = Branch::kExtend;
  trained.action = Pose{3.0F, 4.0F, 0.9F};
  trained.step = 0.1F;
  actions::Commit(t.view(), trained, Reward::kDone, c);
  return t;
}

TEST_CASE("monotone: a rejected attempt keeps the pose and records only the rejected heading") {
  ActionTable<4> t;
  const LearnerConfig c = Monotone();
  Rng rng(3);
  actions::ResetEntry(t.view(), 0, c, rng);
  Decision d = ProposeAlone(t, 0, c, rng);  // (0.1, 0, 0)
  actions::Commit(t.view(), d, Reward::kGood, c);
  d = ProposeAlone(t, 0, c, rng);  // (0.2, 0, 0), base = own pose (0.1, 0)
  CHECK(d.base.x == doctest::Approx(0.1F));
  actions::Commit(t.view(), d, Reward::kBad, c);
  CHECK(t.pose(0).x == doctest::Approx(0.1F));  // the paper would store 0.2
  CHECK(t.pose(0).y == 0.0F);
  CHECK(t.reward(0) == Reward::kBad);
  CHECK(t.rejections(0) == 1);
  // The correction starts from the kept pose, not from "pose minus the step".
  d = ProposeAlone(t, 0, c, rng);
  CHECK(d.branch == Branch::kCorrect);
  CHECK(d.base.x == doctest::Approx(0.1F));
  CHECK(Hypot(d.action.x - 0.1F, d.action.y) == doctest::Approx(0.1F));
  CHECK(std::fabs(d.action.theta) <= c.delta_max_rad + 1e-6F);
}

TEST_CASE("monotone: with the goal teacher no node's distance to its goal ever grows (the paper's does)") {
  // Three separated clusters, one goal each; the large neighbourhood borrows across nodes.
  auto violations = [](UpdateRule rule) {
    static GngEngine e;
    EngineConfig config = test::UnitEngineConfig();
    config.learner.rule = rule;
    config.learner.radius = Radius::kLarge;
    REQUIRE(e.Init(config, 5) == Status::kOk);
    Rng rng(9);
    Descriptor exemplars[3];
    for (auto& x : exemplars) x = test::UniformDescriptor(rng);
    for (int i = 0; i < 3000; ++i) REQUIRE(e.Pretrain(test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3))) == Status::kOk);
    int grew = 0;
    for (int i = 0; i < 6000; ++i) {
      const auto g = static_cast<std::size_t>(i % 3);
      Decision d;
      REQUIRE(e.DecideOn(test::ClusteredDescriptor(rng, exemplars, g), &d) == Status::kOk);
      const float before = GoalError(e.model().actions().pose(d.node), kTableIGoals[g]);
      const std::size_t nodes = e.model().size();
      REQUIRE(e.Reward(GoalReward(d, kTableIGoals[g], 0.1F)) == Status::kOk);
      if (e.model().size() != nodes || !e.model().alive(d.node)) continue;  // the GNG reset slots
      grew += GoalError(e.model().actions().pose(d.node), kTableIGoals[g]) > before ? 1 : 0;
    }
    return grew;
  };
  CHECK(violations(UpdateRule::kMonotone) == 0);
  CHECK(violations(UpdateRule::kPaper) > 0);
}

TEST_CASE("adaptive steps: x growth after a +1, x shrink after a -1, within [step_min, step_max]") {
  ActionTable<4> t;
  LearnerConfig c = Monotone();
  c.step_len = 1.0F;
  c.step_growth = 2.0F;
  c.step_shrink = 0.5F;
  c.step_min = 0.3F;
  c.step_max = 3.0F;
  Rng rng(1);
  actions::ResetEntry(t.view(), 0, c, rng);
  const float expected_good[] = {1.0F, 2.0F, 3.0F, 3.0F};  // 4 is clamped to step_max
  float x = 0.0F;
  for (float step : expected_good) {
    const Decision d = ProposeAlone(t, 0, c, rng);
    CHECK(d.step == step);
    x += step;
    CHECK(d.action.x == doctest::Approx(x));
    actions::Commit(t.view(), d, Reward::kGood, c);
  }
  // The +1 before still grows (6, clamped to 3), then x 0.5 per -1 down to step_min.
  const float expected_bad[] = {3.0F, 1.5F, 0.75F, 0.375F, 0.3F};
  for (float step : expected_bad) {
    const Decision d = ProposeAlone(t, 0, c, rng);
    CHECK(d.step == step);
    actions::Commit(t.view(), d, Reward::kBad, c);
  }
  CHECK(t.pose(0).x == doctest::Approx(9.0F));  // monotone: no rejected attempt was stored
}

TEST_CASE("alternate search: +d, -d, +2d, -2d, ... from the last accepted heading, then the sweep restarts smaller") {
  ActionTable<4> t;
  LearnerConfig c = Monotone();
  c.search = HeadingSearch::kAlternate;
  c.delta_max_rad = 60.0F * kDeg;  // headings 60, -60, 120, -120, 180: a sweep of five
  c.step_len = 1.0F;
  c.step_shrink = 0.5F;
  Rng rng(1);
  actions::ResetEntry(t.view(), 0, c, rng);
  Decision d = ProposeAlone(t, 0, c, rng);
  actions::Commit(t.view(), d, Reward::kGood, c);  // pose (1, 0), heading 0
  d = ProposeAlone(t, 0, c, rng);
  actions::Commit(t.view(), d, Reward::kBad, c);  // the overshoot: the next step shrinks
  const float headings[] = {60.0F, -60.0F, 120.0F, -120.0F, 180.0F, -120.0F};
  const float steps[] = {0.5F, 0.5F, 0.5F, 0.5F, 0.5F, 0.25F};  // one shrink per sweep
  for (int k = 0; k < 6; ++k) {
    d = ProposeAlone(t, 0, c, rng);
    CHECK(d.branch == Branch::kCorrect);
    CHECK(std::fabs(WrapAngle(d.action.theta - headings[k] * kDeg)) < 1e-4F);
    CHECK(d.step == steps[k]);
    CHECK(d.base.x == doctest::Approx(1.0F));  // always from the kept pose
    actions::Commit(t.view(), d, Reward::kBad, c);
  }
  // No random draws: the same sequence whatever the PRNG.
  CHECK(rng.state() == Rng(1).state());
}

TEST_CASE("world clamp: an action never leaves the square the robot can reach") {
  ActionTable<4> t;
  LearnerConfig c = Monotone();
  c.world_half_extent = kTurtlesimHalfExtent;
  c.step_len = 4.0F;
  c.step_max = 10.0F;
  c.step_growth = 2.0F;
  Rng rng(1);
  actions::ResetEntry(t.view(), 0, c, rng);
  for (int k = 0; k < 4; ++k) {
    const Decision d = ProposeAlone(t, 0, c, rng);
    CHECK(std::fabs(d.action.x) <= kTurtlesimHalfExtent);
    CHECK(std::fabs(d.action.y) <= kTurtlesimHalfExtent);
    actions::Commit(t.view(), d, Reward::kGood, c);
  }
  CHECK(t.pose(0).x == kTurtlesimHalfExtent);  // 4 + 8 + ... stops at the wall
}

TEST_CASE("spread: a fresh node tries a trained node's action as it is, once") {
  LearnerConfig c = Monotone();
  c.spread = Spread::kNeighbours;
  Rng rng(1);
  ActionTable<4> t = WithNodeOneTrained(c, rng);
  REQUIRE(t.trained(1));
  actions::ClusterHint hint;
  hint.adopt = 1;
  Decision d = ProposeAlone(t, 0, c, rng, hint);
  CHECK(d.branch == Branch::kAdopt);
  CHECK(d.source == 1);
  CHECK(d.action.x == 3.0F);
  CHECK(d.action.y == 4.0F);
  // Refused: node 0 keeps its pose and is never offered it again.
  actions::Commit(t.view(), d, Reward::kBad, c);
  CHECK(t.pose(0).x == 0.0F);
  CHECK(t.adoption_refused(0));
  d = ProposeAlone(t, 0, c, rng, hint);
  CHECK(d.branch == Branch::kExtend);
  // Node 2 accepts it: done at once.
  d = ProposeAlone(t, 2, c, rng, hint);
  actions::Commit(t.view(), d, Reward::kDone, c);
  CHECK(t.trained(2));
  CHECK(t.pose(2).x == 3.0F);
  // Without spread the hint is ignored.
  LearnerConfig off = c;
  off.spread = Spread::kNone;
  CHECK(ProposeAlone(t, 3, off, rng, hint).branch == Branch::kExtend);
}

TEST_CASE("spread: an untrained node continues its cluster's newest walk, a -1 is that walk's") {
  ActionTable<4> t;
  LearnerConfig c = Monotone();
  c.spread = Spread::kNeighbours;
  c.step_len = 1.0F;
  c.step_growth = 2.0F;
  Rng rng(1);
  for (std::size_t i = 0; i < 4; ++i) actions::ResetEntry(t.view(), i, c, rng);
  Decision d = ProposeAlone(t, 0, c, rng);  // node 0: (1, 0), accepted
  actions::Commit(t.view(), d, Reward::kGood, c);
  CHECK(t.stamp(0) == 1U);
  actions::ClusterHint hint;
  hint.follow = 0;
  d = ProposeAlone(t, 1, c, rng, hint);  // node 1 walks on from node 0: (1 + 2, 0)
  CHECK(d.follows);
  CHECK(d.source == 0);
  CHECK(d.action.x == doctest::Approx(3.0F));
  CHECK(d.base.x == doctest::Approx(1.0F));  // judged against the walk's pose
  actions::Commit(t.view(), d, Reward::kGood, c);
  CHECK(t.pose(1).x == doctest::Approx(3.0F));
  CHECK(t.stamp(1) == 2U);
  // Node 0 now follows node 1; its -1 is node 1's rejection, node 0 is untouched.
  hint.follow = 1;
  d = ProposeAlone(t, 0, c, rng, hint);
  CHECK(d.action.x == doctest::Approx(7.0F));
  actions::Commit(t.view(), d, Reward::kBad, c);
  CHECK(t.pose(0).x == doctest::Approx(1.0F));
  CHECK(t.reward(0) == Reward::kGood);
  CHECK(t.reward(1) == Reward::kBad);
  CHECK(t.rejections(1) == 1);
  CHECK(t.pose(1).x == doctest::Approx(3.0F));
  // An older walk is not followed.
  hint.follow = 0;
  CHECK_FALSE(ProposeAlone(t, 1, c, rng, hint).follows);
}

TEST_CASE("taught: the world's 4 x 4 cells, worked out by hand") {
  LearnerConfig c;
  c.world_half_extent = kTurtlesimHalfExtent;  // cells 2.77 units wide, x first
  CHECK(actions::TaughtCell(Pose{0.0F, 0.0F, 0.0F}, c) == 2U + 4U * 2U);  // the spawn: a cell corner
  CHECK(actions::TaughtCell(Pose{3.95F, 3.95F, 0.0F}, c) == 3U + 4U * 3U);
  CHECK(actions::TaughtCell(Pose{3.95F, -3.95F, 0.0F}, c) == 3U + 4U * 0U);
  CHECK(actions::TaughtCell(Pose{-3.95F, -3.95F, 0.0F}, c) == 0U);
  CHECK(actions::TaughtCell(Pose{-1.0F, 2.0F, 0.0F}, c) == 1U + 4U * 2U);
  CHECK(actions::TaughtCell(Pose{40.0F, -40.0F, 0.0F}, c) == 3U);  // outside: the border cell
  c.world_half_extent = 0.0F;  // unbounded: cells of 4 units over [-8, 8]
  CHECK(actions::TaughtCell(Pose{-5.0F, 7.9F, 0.0F}, c) == 0U + 4U * 3U);
  CHECK(actions::TaughtCell(Pose{0.0F, 0.0F, 0.0F}, c) == 2U + 4U * 2U);
}

TEST_CASE("taught: a node tries each taught action once per cell, a walking node too, done clears the record") {
  LearnerConfig c = FewRewardsLearner();
  c.spread = Spread::kTaught;
  Rng rng(1);
  ActionTable<4> t = WithNodeOneTrained(c, rng);
  REQUIRE(t.trained(1));
  const std::uint16_t cell = static_cast<std::uint16_t>(1U << actions::TaughtCell(t.pose(1), c));
  actions::ClusterHint hint;
  hint.adopt = 1;
  Decision d = ProposeAlone(t, 0, c, rng, hint);
  CHECK(d.branch == Branch::kAdopt);
  actions::Commit(t.view(), d, Reward::kBad, c);  // not node 0's: its pose stays, the cell is tried
  CHECK(t.pose(0).x == 0.0F);
  CHECK(t.reward(0) == Reward::kUnset);
  CHECK(t.tried(0) == cell);
  CHECK(actions::WantsAdoption(t.view(), 0, c));  // another cell's action may still come
  // A walking node (last reward -1) still tries what was taught; a +1 walks on from it.
  d = ProposeAlone(t, 2, c, rng);
  actions::Commit(t.view(), d, Reward::kBad, c);
  REQUIRE(t.reward(2) == Reward::kBad);
  REQUIRE(actions::WantsAdoption(t.view(), 2, c));
  d = ProposeAlone(t, 2, c, rng, hint);
  CHECK(d.branch == Branch::kAdopt);
  actions::Commit(t.view(), d, Reward::kGood, c);
  CHECK(t.pose(2).x == 3.0F);
  CHECK(t.reward(2) == Reward::kGood);
  CHECK(t.tried(2) == cell);
  // Done clears the record: a node that is taught has tried nothing yet.
  d = ProposeAlone(t, 2, c, rng);
  actions::Commit(t.view(), d, Reward::kDone, c);
  CHECK(t.trained(2));
  CHECK(t.tried(2) == 0U);
  // A trained node that misses learns again, and does not offer itself its own cell.
  d = ProposeAlone(t, 1, c, rng);
  REQUIRE(d.branch == Branch::kTrained);
  actions::Commit(t.view(), d, Reward::kBad, c);
  CHECK(t.reward(1) == Reward::kBad);
  CHECK(t.tried(1) == cell);
}

TEST_CASE("taught: the GNG offers the trained node nearest to the input, anywhere, skipping tried cells") {
  GngModel<8> m;
  LearnerConfig c = FewRewardsLearner();
  c.spread = Spread::kTaught;
  GngConfig g;
  g.lambda = 1000000;  // no insertion: the two seeds stay the only nodes
  Rng rng(3);
  REQUIRE(m.Init(g, c, rng) == Status::kOk);
  Descriptor a = Descriptor::Zero();
  Descriptor b = Descriptor::Zero();
  b[0] = 1.0F;
  REQUIRE(m.Pretrain(a, c, rng) == Status::kOk);
  REQUIRE(m.Pretrain(b, c, rng) == Status::kOk);
  const NodeIndex na = m.Reference(a);
  const NodeIndex nb = m.Reference(b);
  REQUIRE(na != nb);
  // Teach node a (3, 4) by hand.
  Decision d;
  REQUIRE(m.Propose(a, c, rng, &d) == Status::kOk);
  d.action = Pose{3.0F, 4.0F, 0.9F};
  m.Commit(a, d, Reward::kDone, c, rng);
  REQUIRE(m.actions().trained(na));
  // Node b is offered a's action; refused, it walks on its own (no other taught cell).
  REQUIRE(m.Propose(b, c, rng, &d) == Status::kOk);
  CHECK(d.node == nb);
  CHECK(d.branch == Branch::kAdopt);
  CHECK(d.source == na);
  m.Commit(b, d, Reward::kBad, c, rng);
  REQUIRE(m.Propose(b, c, rng, &d) == Status::kOk);
  CHECK(d.branch == Branch::kExtend);
  // With kNeighbours the refused adoption is not offered again either, but a walking node
  // is never offered one: only kTaught tries what was taught on a node that has walked.
  m.Commit(b, d, Reward::kBad, c, rng);
  LearnerConfig one_hop = c;
  one_hop.spread = Spread::kNeighbours;
  REQUIRE(m.Propose(b, one_hop, rng, &d) == Status::kOk);
  CHECK(d.branch != Branch::kAdopt);
}

#if BECKON_WITH_SHARE
TEST_CASE("shared: a refused adoption is refused for the given nearest nodes too, not for a done one") {
  LearnerConfig c = FewRewardsLearner();
  c.spread = Spread::kShared;
  Rng rng(1);
  ActionTable<4> t = WithNodeOneTrained(c, rng);
  const std::uint16_t cell = static_cast<std::uint16_t>(1U << actions::TaughtCell(t.pose(1), c));
  actions::ClusterHint hint;
  hint.adopt = 1;
  const Decision d = ProposeAlone(t, 0, c, rng, hint);
  REQUIRE(d.branch == Branch::kAdopt);
  const NodeIndex near[] = {0, 2, 1};  // entry 3 is not among the nearest
  // Only a "bad" to an adoption under kShared is shared: a "good", or kTaught, leaves the others.
  actions::ShareRefusal(t.view(), d, Reward::kGood, near, 3, c);
  LearnerConfig taught = c;
  taught.spread = Spread::kTaught;
  actions::ShareRefusal(t.view(), d, Reward::kBad, near, 3, taught);
  Decision walked = d;
  walked.branch = Branch::kExtend;
  actions::ShareRefusal(t.view(), walked, Reward::kBad, near, 3, c);
  for (std::size_t i = 0; i < 4; ++i) CHECK(t.tried(i) == 0U);
  actions::ShareRefusal(t.view(), d, Reward::kBad, near, 3, c);
  actions::Commit(t.view(), d, Reward::kBad, c);
  CHECK(t.tried(0) == cell);
  CHECK(t.tried(2) == cell);
  CHECK(t.tried(1) == 0U);  // done: nothing to refuse
  CHECK(t.tried(3) == 0U);  // not among the nearest
  CHECK(t.pose(2).x == 0.0F);  // the rest of entry 2 is untouched
  CHECK(t.reward(2) == Reward::kUnset);
}

TEST_CASE("shared: in the GNG, a node near the one that refused is not offered that action; under taught it is") {
  for (const Spread spread : {Spread::kShared, Spread::kTaught}) {
    CAPTURE(SpreadName(spread));
    GngModel<8> m;
    LearnerConfig c = FewRewardsLearner();
    c.spread = spread;
    GngConfig g;
    g.lambda = 2;  // one insertion in pretraining: three nodes
    Rng rng(3);
    REQUIRE(m.Init(g, c, rng) == Status::kOk);
    Descriptor a = Descriptor::Zero();
    Descriptor b = Descriptor::Zero();
    b[0] = 1.0F;
    for (const Descriptor* x : {&a, &b, &a, &b}) REQUIRE(m.Pretrain(*x, c, rng) == Status::kOk);
    REQUIRE(m.size() == 3);
    // The three nodes along the line from a to b, by their first component: ends and middle.
    NodeIndex nodes[3];
    std::size_t n = 0;
    for (std::size_t i = 0; i < 8; ++i) {
      if (m.alive(i)) nodes[n++] = static_cast<NodeIndex>(i);
    }
    for (std::size_t i = 1; i < 3; ++i) {
      for (std::size_t k = i; k > 0 && m.gng().weight(nodes[k])[0] < m.gng().weight(nodes[k - 1])[0]; --k) {
        const NodeIndex t = nodes[k];
        nodes[k] = nodes[k - 1];
        nodes[k - 1] = t;
      }
    }
    // Teach the end at a by hand, at its own weight.
    const Descriptor x0 = m.gng().weight(nodes[0]);
    Decision d;
    REQUIRE(m.Propose(x0, c, rng, &d) == Status::kOk);
    REQUIRE(d.node == nodes[0]);
    d.action = Pose{3.0F, 4.0F, 0.9F};
    m.Commit(x0, d, Reward::kDone, c, rng);
    REQUIRE(m.actions().trained(nodes[0]));
    // The middle node is offered that action (both spreads) and refuses it.
    const Descriptor x1 = m.gng().weight(nodes[1]);
    REQUIRE(m.Propose(x1, c, rng, &d) == Status::kOk);
    REQUIRE(d.node == nodes[1]);
    CHECK(d.branch == Branch::kAdopt);
    CHECK(d.source == nodes[0]);
    m.Commit(x1, d, Reward::kBad, c, rng);
    // The end at b: among the 16 nearest of the refusal's input and nearer to it than to the
    // refused node, so kShared does not offer that action again.
    const Descriptor x2 = m.gng().weight(nodes[2]);
    REQUIRE(m.Propose(x2, c, rng, &d) == Status::kOk);
    REQUIRE(d.node == nodes[2]);
    CHECK((d.branch == Branch::kAdopt) == (spread == Spread::kTaught));
  }
}
#endif

LearnerConfig RegionSearch() {
  LearnerConfig c = FewRewardsLearner();
  c.search = HeadingSearch::kRegion;
  return c;
}

// The box of entry i in turtlesim units.
struct Box {
  float x_lo, x_hi, y_lo, y_hi;
};
Box BoxOf(const ActionTable<4>& t, std::size_t i, const LearnerConfig& c) {
  const Region& r = t.region(i);
  const float u = c.world_half_extent / static_cast<float>(kRegionUnits);
  return {static_cast<float>(r.x_lo) * u, static_cast<float>(r.x_hi) * u, static_cast<float>(r.y_lo) * u,
          static_cast<float>(r.y_hi) * u};
}
bool Holds(const Box& b, float x, float y) { return x >= b.x_lo && x <= b.x_hi && y >= b.y_lo && y <= b.y_hi; }

TEST_CASE("region: the first answers, worked out by hand") {
  ActionTable<4> t;
  const LearnerConfig c = RegionSearch();
  Rng rng(1);
  actions::ResetEntry(t.view(), 0, c, rng);
  CHECK(t.region(0).x_lo == -kRegionUnits);
  CHECK(t.region(0).y_hi == kRegionUnits);
  // The base (0, 0) is the middle of the world's x range: the cut moves half a step (0.5) off
  // it, to the lower side on a tie, so the action is the base mirrored across x = -0.5: one
  // step, a move a person sees.
  Decision d = ProposeAlone(t, 0, c, rng);
  CHECK(d.action.x == doctest::Approx(-c.step_len));
  CHECK(d.action.y == 0.0F);
  CHECK(d.base.x == 0.0F);
  // "Not closer": the goal lies at x >= -0.5, rounded outwards to whole units.
  actions::Commit(t.view(), d, Reward::kBad, c);
  const float u = c.world_half_extent / static_cast<float>(kRegionUnits);
  CHECK(t.region(0).x_lo == static_cast<std::int16_t>(std::floor(-0.5F * c.step_len / u)));
  CHECK(t.region(0).x_hi == kRegionUnits);
  CHECK(t.pose(0).x == 0.0F);  // monotone: a rejected attempt is not stored
  // Now y is the longer side: mirrored across y = -0.5; then x halves [-0.5, 5.54]: the base
  // (0, 0) mirrored across its middle 2.522 lands at 5.044.
  d = ProposeAlone(t, 0, c, rng);
  CHECK(d.action.y == doctest::Approx(-c.step_len));
  actions::Commit(t.view(), d, Reward::kBad, c);
  d = ProposeAlone(t, 0, c, rng);
  CHECK(d.action.x == doctest::Approx(c.world_half_extent - 0.5F * c.step_len).epsilon(0.001));
  CHECK(d.action.y == 0.0F);
  actions::Commit(t.view(), d, Reward::kGood, c);
  CHECK(t.pose(0).x == d.action.x);  // a +1 is stored
  CHECK(BoxOf(t, 0, c).x_lo == doctest::Approx(0.5F * (c.world_half_extent - 0.5F * c.step_len)).epsilon(0.001));
}

// Every goal of a grid over the world is reached, and the median goal within 14 answers: two
// per halving of the box (one per axis) from the world's 11.09 units down to region_settle
// (2 x 5.8), the centre, and one for the first cut, which cannot halve (the base sits in the
// middle). A goal in the corner of a settled box is missed by its centre and searched again
// from region_widen x region_settle: such goals take longer.
TEST_CASE("region: with the goal teacher the goal never leaves the box, every goal is reached, the median in 14 answers") {
  const LearnerConfig c = RegionSearch();
  int counts[61] = {};
  for (int gx = -5; gx <= 5; ++gx) {
    for (int gy = -5; gy <= 5; ++gy) {
      const Goal goal{static_cast<float>(gx) * 1.05F, static_cast<float>(gy) * 1.05F, 0.0F};
      ActionTable<4> t;
      Rng rng(2);
      actions::ResetEntry(t.view(), 0, c, rng);
      int answers = 0;
      for (; answers < 60; ++answers) {
        const Decision d = ProposeAlone(t, 0, c, rng);
        CHECK(std::fabs(d.action.x) <= c.world_half_extent);
        CHECK(std::fabs(d.action.y) <= c.world_half_extent);
        const Reward r = GoalReward(d, goal, 0.1F);
        actions::Commit(t.view(), d, r, c);
        if (r == Reward::kDone) break;
        CHECK(Holds(BoxOf(t, 0, c), goal.x, goal.y));
      }
      ++counts[answers];
      CHECK(t.trained(0));
    }
  }
  int seen = 0;
  int median = 0;
  while (seen + counts[median] <= 121 / 2) seen += counts[median++];
  CHECK(median + 1 <= 14);  // answers = index + 1
}

TEST_CASE("region: a settled box whose centre is not done grows around it, contradicting answers give the world back") {
  ActionTable<4> t;
  LearnerConfig c = RegionSearch();
  c.region_widen = kDefaultRegionWiden;  // a box smaller than the world (the preset's is wider)
  Rng rng(3);
  actions::ResetEntry(t.view(), 0, c, rng);
  const Goal goal{2.0F, -1.0F, 0.0F};
  Decision d;
  for (int k = 0; k < 40; ++k) {  // the goal teacher with a tolerance too small to be met
    d = ProposeAlone(t, 0, c, rng);
    const Box before = BoxOf(t, 0, c);
    const bool settled = before.x_hi - before.x_lo <= c.region_settle && before.y_hi - before.y_lo <= c.region_settle;
    actions::Commit(t.view(), d, GoalReward(d, goal, 1e-6F), c);
    if (settled) break;
  }
  // The centre was tried: the box is now region_widen x region_settle around it.
  const Box widened = BoxOf(t, 0, c);
  CHECK(widened.x_hi - widened.x_lo == doctest::Approx(c.region_widen * c.region_settle).epsilon(0.001));
  CHECK(Holds(widened, goal.x, goal.y));
  CHECK(Holds(widened, d.action.x, d.action.y));
  // A person errs: "closer" for an action, then "closer" for the way back. The second answer
  // leaves nothing of the box (both sides of one bisector): the whole world again.
  ActionTable<4> u;
  actions::ResetEntry(u.view(), 0, c, rng);
  Decision out;
  out.node = 0;
  out.source = 0;
  out.branch = Branch::kExtend;
  out.base = Pose{};
  out.action = Pose{4.0F, 0.0F, 0.0F};
  out.step = 1.0F;
  actions::Commit(u.view(), out, Reward::kBad, c);  // the goal is at x <= 2
  Decision back = out;
  back.base = Pose{};
  back.action = Pose{5.0F, 0.0F, 0.0F};
  actions::Commit(u.view(), back, Reward::kGood, c);  // ... and at x >= 2.5
  CHECK(u.region(0).x_lo == kWholeWorld.x_lo);
  CHECK(u.region(0).x_hi == kWholeWorld.x_hi);
}

TEST_CASE("region: under the few-rewards preset a box settled away from the goal grows to take it back") {
  const LearnerConfig c = FewRewardsLearner();
  ActionTable<4> t;
  Rng rng(3);
  actions::ResetEntry(t.view(), 0, c, rng);
  // Every answer as if the goal were at (-3, -3): the box settles there, and the goal at (2.5, 3)
  // is cut off (a person who got one answer wrong, many times over).
  const Goal wrong{-3.0F, -3.0F, 0.0F};
  const Goal goal{2.5F, 3.0F, 0.0F};
  Decision d;
  bool settled = false;
  for (int k = 0; k < 60 && !settled; ++k) {
    d = ProposeAlone(t, 0, c, rng);
    const Box before = BoxOf(t, 0, c);
    settled = before.x_hi - before.x_lo <= c.region_settle && before.y_hi - before.y_lo <= c.region_settle;
    actions::Commit(t.view(), d, GoalReward(d, wrong, 1e-6F), c);  // the centre is never "done"
  }
  REQUIRE(settled);
  // The box reaches 6.4 units from the missed centre (to the wall on the near side): the goal
  // lies in it again.
  const Box widened = BoxOf(t, 0, c);
  const float h = c.world_half_extent;
  CHECK(Holds(widened, goal.x, goal.y));
  CHECK(Holds(widened, -h, -h));
  CHECK(widened.x_hi >= d.action.x + 6.3F);
  CHECK(widened.y_hi >= d.action.y + 6.3F);
  // The default widening keeps a box of 3.2 units around the settled centre: the goal stays out.
  LearnerConfig narrow = c;
  narrow.region_widen = kDefaultRegionWiden;
  ActionTable<4> u;
  actions::ResetEntry(u.view(), 0, narrow, rng);
  settled = false;
  for (int k = 0; k < 60 && !settled; ++k) {
    d = ProposeAlone(u, 0, narrow, rng);
    const Box before = BoxOf(u, 0, narrow);
    settled = before.x_hi - before.x_lo <= narrow.region_settle && before.y_hi - before.y_lo <= narrow.region_settle;
    actions::Commit(u.view(), d, GoalReward(d, wrong, 1e-6F), narrow);
  }
  REQUIRE(settled);
  CHECK_FALSE(Holds(BoxOf(u, 0, narrow), goal.x, goal.y));
}

TEST_CASE("region: any answers keep the box inside the world and the actions finite, it needs a world") {
  const LearnerConfig c = RegionSearch();
  ActionTable<4> t;
  Rng rng(4);
  Rng answers(5);
  actions::ResetEntry(t.view(), 0, c, rng);
  for (int k = 0; k < 2000; ++k) {
    const Decision d = ProposeAlone(t, 0, c, rng);
    CHECK(std::isfinite(d.action.x));
    CHECK(std::fabs(d.action.x) <= c.world_half_extent);
    CHECK(std::fabs(d.action.y) <= c.world_half_extent);
    CHECK(d.step >= c.step_min);
    CHECK(d.step <= c.step_max);
    const Reward r = answers.Uniform01() < 0.5F ? Reward::kGood : Reward::kBad;
    actions::Commit(t.view(), d, r, c);
    const Region& g = t.region(0);
    CHECK(g.x_lo <= g.x_hi);
    CHECK(g.y_lo <= g.y_hi);
    CHECK(g.x_lo >= -kRegionUnits);
    CHECK(g.y_lo >= -kRegionUnits);
  }
  LearnerConfig unbounded = c;
  unbounded.world_half_extent = 0.0F;
  CHECK(unbounded.Validate() == Status::kInvalidConfig);
  LearnerConfig odd = c;
  odd.region_widen = 0.5F;
  CHECK(odd.Validate() == Status::kInvalidConfig);
  odd = c;
  odd.region_settle = 0.0F;
  CHECK(odd.Validate() == Status::kInvalidConfig);
}

TEST_CASE("region: a trained node that misses searches the whole world again, other searches never touch the box") {
  const LearnerConfig c = RegionSearch();
  Rng rng(6);
  ActionTable<4> t = WithNodeOneTrained(c, rng);
  Decision d = ProposeAlone(t, 1, c, rng);
  REQUIRE(d.branch == Branch::kTrained);
  actions::Commit(t.view(), d, Reward::kBad, c);  // retrain_on_miss (the preset)
  CHECK(t.reward(1) == Reward::kBad);
  CHECK(t.region(1).x_lo == kWholeWorld.x_lo);
  CHECK(t.region(1).y_hi == kWholeWorld.y_hi);
  LearnerConfig alternate = FewRewardsLearner();
  alternate.search = HeadingSearch::kAlternate;
  ActionTable<4> a;
  actions::ResetEntry(a.view(), 0, alternate, rng);
  for (int k = 0; k < 10; ++k) {
    d = ProposeAlone(a, 0, alternate, rng);
    actions::Commit(a.view(), d, k % 2 == 0 ? Reward::kGood : Reward::kBad, alternate);
    CHECK(a.region(0).x_lo == kWholeWorld.x_lo);
    CHECK(a.region(0).x_hi == kWholeWorld.x_hi);
  }
}

// A person judges a performance against the end they saw last. After a refused adoption that is
// the refused taught action, far from the node's own pose: the node's next step must be read
// against it, or a "closer" (than that far end) is taken for "closer than my pose" and the box
// loses the goal.
TEST_CASE("region: after a refused adoption the node's next step is based on the refused end, once") {
  const LearnerConfig c = RegionSearch();
  Rng rng(2);
  ActionTable<4> t = WithNodeOneTrained(c, rng);  // node 1 taught at (3, 4)
  CHECK_FALSE(t.refused().set);
  const Goal goal{-3.95F, -3.95F, 0.0F};  // node 0's gesture is another one
  actions::ClusterHint hint;
  hint.adopt = 1;
  Decision d = ProposeAlone(t, 0, c, rng, hint);
  REQUIRE(d.branch == Branch::kAdopt);
  CHECK(d.base.x == 0.0F);  // nothing was refused yet: the node's own pose
  REQUIRE(GoalReward(d, goal, 0.1F) == Reward::kBad);
  actions::Commit(t.view(), d, Reward::kBad, c);
  REQUIRE(t.refused().set);
  CHECK(t.refused().node == 0);
  CHECK(t.refused().action.x == 3.0F);
  CHECK(t.refused().action.y == 4.0F);
  // Another node's step is its own: the person saw this end for node 0's gesture.
  const Decision other = ProposeAlone(t, 2, c, rng);
  CHECK(other.base.x == 0.0F);
  CHECK(other.base.y == 0.0F);
  // Node 0 steps from the refused end, inside its box; the goal teacher compares with that base
  // as the person does, and the cut keeps the goal.
  d = ProposeAlone(t, 0, c, rng);
  CHECK(d.branch != Branch::kAdopt);
  CHECK(d.base.x == 3.0F);
  CHECK(d.base.y == 4.0F);
  CHECK(Holds(BoxOf(t, 0, c), d.action.x, d.action.y));
  const Reward r = GoalReward(d, goal, 0.1F);
  CHECK(r == Reward::kGood);
  actions::Commit(t.view(), d, r, c);
  CHECK(Holds(BoxOf(t, 0, c), goal.x, goal.y));
  CHECK_FALSE(t.refused().set);  // once: the next step is from the node's own pose again
  d = ProposeAlone(t, 0, c, rng);
  CHECK(d.base.x == t.pose(0).x);
  CHECK(d.base.y == t.pose(0).y);
  // Init clears it.
  hint.adopt = 1;
  ActionTable<4> u = WithNodeOneTrained(c, rng);
  d = ProposeAlone(u, 0, c, rng, hint);
  actions::Commit(u.view(), d, Reward::kBad, c);
  REQUIRE(u.refused().set);
  u.Reset(c, rng);
  CHECK_FALSE(u.refused().set);
  // The walk (--search alternate) keeps its base: only the region search reads the box's cuts
  // against the base.
  LearnerConfig walk = c;
  walk.search = HeadingSearch::kAlternate;
  ActionTable<4> w = WithNodeOneTrained(walk, rng);
  d = ProposeAlone(w, 0, walk, rng, hint);
  actions::Commit(w.view(), d, Reward::kBad, walk);
  d = ProposeAlone(w, 0, walk, rng);
  CHECK(d.base.x == 0.0F);
  CHECK(d.base.y == 0.0F);
}

TEST_CASE("the default learner takes none of the new branches and no new state") {
  ActionTable<4> t;
  const LearnerConfig c;  // the paper
  Rng rng(1);
  actions::ResetEntry(t.view(), 0, c, rng);
  actions::ClusterHint hint;
  hint.adopt = 1;
  hint.follow = 2;
  for (int k = 0; k < 20; ++k) {
    const Decision d = ProposeAlone(t, 0, c, rng, hint);
    CHECK_FALSE(d.follows);
    CHECK(d.branch != Branch::kAdopt);
    CHECK(d.step == c.step_len);
    actions::Commit(t.view(), d, k % 3 == 2 ? Reward::kBad : Reward::kGood, c);
    CHECK(t.step(0) == c.step_len);
  }
}

}  // namespace
}  // namespace beckon
