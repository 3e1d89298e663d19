// Spec §3-§5: the turtle-step action learner (Fig. 6), trained nodes, neighbourhoods, kNN.
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "beckon/actions.h"
#include "beckon/math.h"
#include "beckon/models.h"
#include "beckon/teacher.h"
#include "test_support.h"

namespace beckon {
namespace {

float Dist(const Pose& a, const Pose& b) { return Hypot(a.x - b.x, a.y - b.y); }

TEST_CASE("learner: the Fig. 6 scenario - five good steps straight, a bad one retaken at a corrected angle") {
  ActionTable<2> table;
  LearnerConfig config;
  Rng rng(42);
  actions::ResetEntry(table.view(), 0, config, rng);
  const Goal goal{0.5F, 0.25F, 0.0F};
  const NodeIndex members[] = {0};

  // Steps 1-5: positive reward, each extends the same heading (0) by step_len.
  for (int k = 1; k <= 5; ++k) {
    const Decision d = actions::Propose(table.view(), 0, members, 1, actions::ClusterHint{}, config, rng);
    CHECK(d.branch == Branch::kExtend);
    CHECK(d.action.x == doctest::Approx(0.1F * static_cast<float>(k)));
    CHECK(d.action.y == 0.0F);
    CHECK(d.action.theta == 0.0F);
    CHECK(GoalReward(d, goal, config.step_len) == Reward::kGood);
    actions::Commit(table.view(), d, Reward::kGood, config);
  }
  const Pose point5 = table.pose(0);
  // Step 6 continues straight but moves away from the goal: negative reward.
  const Decision d6 = actions::Propose(table.view(), 0, members, 1, actions::ClusterHint{}, config, rng);
  CHECK(d6.branch == Branch::kExtend);
  CHECK(d6.action.x == doctest::Approx(0.6F));
  CHECK(GoalReward(d6, goal, config.step_len) == Reward::kBad);
  actions::Commit(table.view(), d6, Reward::kBad, config);
  CHECK(table.reward(0) == Reward::kBad);

  // Step 6': retaken from point 5 at a random corrected angle, until it is rewarded.
  float heading = 0.0F;
  bool improved = false;
  for (int attempt = 0; attempt < 200 && !improved; ++attempt) {
    const Decision d = actions::Propose(table.view(), 0, members, 1, actions::ClusterHint{}, config, rng);
    CHECK(d.branch == Branch::kCorrect);
    CHECK(Dist(d.base, point5) == doctest::Approx(0.0F).epsilon(1e-5));
    CHECK(Dist(d.action, point5) == doctest::Approx(0.1F));
    // The correction accumulates on the last attempt's heading, at most delta_max per try.
    CHECK(std::fabs(WrapAngle(d.action.theta - heading)) <= config.delta_max_rad + 1e-6F);
    heading = d.action.theta;
    const Reward r = GoalReward(d, goal, config.step_len);
    actions::Commit(table.view(), d, r, config);
    improved = r == Reward::kGood || r == Reward::kDone;
  }
  CHECK(improved);
  CHECK(heading != 0.0F);
  const Pose g{goal.x, goal.y, 0.0F};
  CHECK(Dist(table.pose(0), g) < Dist(point5, g));  // 6' is closer to the goal than point 5
}

TEST_CASE("learner: reward 0 freezes a node and removes it from its neighbours' candidates") {
  ActionTable<3> table;
  LearnerConfig config;
  Rng rng(1);
  for (std::size_t i = 0; i < 3; ++i) actions::ResetEntry(table.view(), i, config, rng);
  const NodeIndex only0[] = {0};
  // Node 0 walks 3 good steps, then is declared done.
  for (int k = 0; k < 3; ++k) {
    const Decision d = actions::Propose(table.view(), 0, only0, 1, actions::ClusterHint{}, config, rng);
    actions::Commit(table.view(), d, Reward::kGood, config);
  }
  const Decision last = actions::Propose(table.view(), 0, only0, 1, actions::ClusterHint{}, config, rng);
  actions::Commit(table.view(), last, Reward::kDone, config);
  CHECK(table.trained(0));
  const Pose frozen = table.pose(0);

  // Frozen: the same action, whatever the reward (retrain-on-miss off).
  const Decision t = actions::Propose(table.view(), 0, only0, 1, actions::ClusterHint{}, config, rng);
  CHECK(t.branch == Branch::kTrained);
  CHECK(t.action.x == frozen.x);
  actions::Commit(table.view(), t, Reward::kBad, config);
  CHECK(table.trained(0));
  CHECK(table.pose(0).x == frozen.x);

  // Node 1 (fresh) with the trained node 0 in its neighbourhood extends itself, not node 0.
  const NodeIndex nb1[] = {1, 0};
  const Decision d1 = actions::Propose(table.view(), 1, nb1, 2, actions::ClusterHint{}, config, rng);
  CHECK(d1.branch == Branch::kExtend);
  CHECK(d1.source == 1);
  CHECK(d1.action.x == doctest::Approx(0.1F));

  // Node 2 with a positively rewarded neighbour of higher Q extends the neighbour (eq. 3).
  actions::Commit(table.view(), d1, Reward::kGood, config);  // node 1 at (0.1, 0), good
  const NodeIndex nb2[] = {2, 1};
  const Decision d2 = actions::Propose(table.view(), 2, nb2, 2, actions::ClusterHint{}, config, rng);
  CHECK(d2.branch == Branch::kExtend);
  CHECK(d2.source == 1);
  CHECK(d2.action.x == doctest::Approx(0.2F));
}

TEST_CASE("learner: options - strict Q, retrain on miss, random initial heading") {
  LearnerConfig config;
  Rng rng(9);
  ActionTable<2> table;
  for (std::size_t i = 0; i < 2; ++i) actions::ResetEntry(table.view(), i, config, rng);
  const NodeIndex self0[] = {0};
  // Node 0: three good steps then a bad one (Q = 0.4, r = -1). Node 1: one good step (Q 0.1).
  for (int k = 0; k < 4; ++k) {
    const Decision d = actions::Propose(table.view(), 0, self0, 1, actions::ClusterHint{}, config, rng);
    actions::Commit(table.view(), d, k < 3 ? Reward::kGood : Reward::kBad, config);
  }
  const NodeIndex self1[] = {1};
  actions::Commit(table.view(), actions::Propose(table.view(), 1, self1, 1, actions::ClusterHint{}, config, rng), Reward::kGood, config);
  const NodeIndex nb[] = {0, 1};
  CHECK(actions::Propose(table.view(), 0, nb, 2, actions::ClusterHint{}, config, rng).branch == Branch::kExtend);
  LearnerConfig strict = config;
  strict.strict_q = true;
  CHECK(actions::Propose(table.view(), 0, nb, 2, actions::ClusterHint{}, strict, rng).branch == Branch::kCorrect);

  // Retrain on miss: a trained node that misses resumes learning.
  Decision done = actions::Propose(table.view(), 1, self1, 1, actions::ClusterHint{}, config, rng);
  actions::Commit(table.view(), done, Reward::kDone, config);
  LearnerConfig retrain = config;
  retrain.retrain_on_miss = true;
  const Decision t = actions::Propose(table.view(), 1, self1, 1, actions::ClusterHint{}, retrain, rng);
  CHECK(t.branch == Branch::kTrained);
  actions::Commit(table.view(), t, Reward::kGood, retrain);  // a "good" agrees: still trained
  CHECK(table.trained(1));
  actions::Commit(table.view(), t, Reward::kBad, retrain);
  CHECK(table.reward(1) == Reward::kBad);

  LearnerConfig random_heading = config;
  random_heading.init_heading = InitHeading::kRandom;
  ActionTable<8> many;
  int distinct = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    actions::ResetEntry(many.view(), i, random_heading, rng);
    CHECK(many.pose(i).theta > -kPi);
    CHECK(many.pose(i).theta <= kPi);
    distinct += (i > 0 && many.pose(i).theta != many.pose(i - 1).theta) ? 1 : 0;
  }
  CHECK(distinct == 7);
}

// A full network (100 nodes) grown from 10,000 inputs around three random exemplars.
void GrowClustered(Gng<100>& g, std::uint64_t seed) {
  REQUIRE(g.Init(GngConfig{}) == Status::kOk);
  Rng rng(seed);
  Descriptor exemplars[3];
  for (auto& e : exemplars) e = test::UniformDescriptor(rng);
  for (int i = 0; i < 10000; ++i) {
    const Descriptor xi = test::ClusteredDescriptor(rng, exemplars, rng.Below(3));
    if (g.Seed(xi) == kNoNode) (void)g.Step(xi, g.FindNearest(xi));
  }
}

TEST_CASE("neighbourhoods: small is {s}, large is s and its links, small <= medium <= large") {
  static Gng<100> g;
  GrowClustered(g, 21);
  int checked = 0;
  int strict_medium = 0;
  for (std::size_t s = 0; s < 100; ++s) {
    if (!g.alive(s)) continue;
    NodeIndex small[100];
    NodeIndex medium[100];
    NodeIndex large[100];
    const std::size_t sn = models::GngNeighbourhood(g.view(), static_cast<NodeIndex>(s), Radius::kSmall, MediumRule::kLinkedMean, small);
    const std::size_t mn = models::GngNeighbourhood(g.view(), static_cast<NodeIndex>(s), Radius::kMedium, MediumRule::kLinkedMean, medium);
    const std::size_t ln = models::GngNeighbourhood(g.view(), static_cast<NodeIndex>(s), Radius::kLarge, MediumRule::kLinkedMean, large);
    CHECK(sn == 1);
    CHECK(small[0] == s);
    CHECK(medium[0] == s);
    CHECK(large[0] == s);
    std::size_t links = 0;
    g.ForEachNeighbour(s, [&](NodeIndex) { ++links; });
    CHECK(ln == links + 1);
    for (std::size_t m = 1; m < mn; ++m) {  // medium members are linked, so in large
      bool in_large = false;
      for (std::size_t l = 1; l < ln; ++l) in_large = in_large || large[l] == medium[m];
      CHECK(in_large);
    }
    CHECK(mn >= (ln > 1 ? 2U : 1U));  // at least the nearest link is within the mean
    CHECK(mn <= ln);
    strict_medium += (mn < ln) ? 1 : 0;
    ++checked;
  }
  CHECK(checked == 100);
  CHECK(strict_medium > 0);  // medium is a real restriction somewhere
}

TEST_CASE("gng: the medium radius alternatives of spec section 4 against a double-precision oracle") {
  static Gng<100> g;
  GrowClustered(g, 22);
  auto dist = [&](std::size_t a, std::size_t b) { return (g.weight(a).cast<double>() - g.weight(b).cast<double>()).norm(); };
  double edge_sum = 0.0;
  int edges = 0;
  for (std::size_t i = 0; i < 100; ++i) {
    if (!g.alive(i)) continue;
    g.ForEachNeighbour(i, [&](NodeIndex j) {
      if (j > i) edge_sum += dist(i, j), ++edges;
    });
  }
  REQUIRE(edges > 0);
  const double edge_mean = edge_sum / edges;
  int differs_from_default = 0;
  for (std::size_t s = 0; s < 100; ++s) {
    if (!g.alive(s)) continue;
    std::set<std::size_t> linked;
    double sum = 0.0;
    g.ForEachNeighbour(s, [&](NodeIndex j) { linked.insert(j), sum += dist(s, j); });
    const double mean = linked.empty() ? 0.0 : sum / static_cast<double>(linked.size());
    std::set<std::size_t> want_edge{s};
    std::set<std::size_t> want_all{s};
    for (std::size_t j : linked) {
      if (dist(s, j) <= edge_mean) want_edge.insert(j);
    }
    for (std::size_t j = 0; j < 100 && !linked.empty(); ++j) {
      if (g.alive(j) && dist(s, j) <= mean) want_all.insert(j);
    }
    NodeIndex out[100];
    const std::size_t ne = models::GngNeighbourhood(g.view(), static_cast<NodeIndex>(s), Radius::kMedium, MediumRule::kEdgeMean, out);
    CHECK(out[0] == s);
    CHECK(std::set<std::size_t>(out, out + ne) == want_edge);
    const std::size_t na = models::GngNeighbourhood(g.view(), static_cast<NodeIndex>(s), Radius::kMedium, MediumRule::kAllWithin, out);
    CHECK(out[0] == s);
    CHECK(std::set<std::size_t>(out, out + na) == want_all);
    const std::size_t nd = models::GngNeighbourhood(g.view(), static_cast<NodeIndex>(s), Radius::kMedium, MediumRule::kLinkedMean, out);
    differs_from_default += (nd != ne || nd != na) ? 1 : 0;
  }
  CHECK(differs_from_default > 0);  // the rules are not the default under other names
}

TEST_CASE("knn: the k nearest, nearest first, for k = 1, 3, 5") {
  Descriptor memory[8];
  for (int i = 0; i < 8; ++i) memory[i] = Descriptor::Constant(0.1F * static_cast<float>(i));
  const Descriptor xi = Descriptor::Constant(0.32F);  // order: 3, 4, 2, 5, 1, 6, ...
  const NodeIndex expected[5] = {3, 4, 2, 5, 1};
  for (std::size_t k : {1U, 3U, 5U}) {
    NodeIndex out[kMaxK];
    const std::size_t n = models::KNearest(memory, 8, xi, k, out);
    CHECK(n == k);
    for (std::size_t i = 0; i < n; ++i) CHECK(out[i] == expected[i]);
  }
  NodeIndex out[kMaxK];
  CHECK(models::KNearest(memory, 2, xi, 5, out) == 2);  // fewer entries than k
  // Ties keep the lower index.
  Descriptor twins[3] = {Descriptor::Ones(), Descriptor::Zero(), Descriptor::Zero()};
  CHECK(models::KNearest(twins, 3, Descriptor::Zero(), 1, out) == 1);
  CHECK(out[0] == 1);

  // The kNN model runs the same learner on the k nearest memory entries.
  static KnnModel<16> knn;
  LearnerConfig config;
  config.radius = Radius::kMedium;  // k = 3
  Rng rng(4);
  REQUIRE(knn.Init(GngConfig{}, config, rng) == Status::kOk);
  Decision d;
  CHECK(knn.Propose(xi, config, rng, &d) == Status::kEmptyModel);
  for (const auto& m : memory) REQUIRE(knn.Pretrain(m, config, rng) == Status::kOk);
  REQUIRE(knn.Propose(xi, config, rng, &d) == Status::kOk);
  CHECK(d.node == 3);
  knn.Commit(xi, d, Reward::kGood, config, rng);  // entry 3 at (0.1, 0), good
  const Descriptor near4 = Descriptor::Constant(0.41F);  // nearest 4, then 3 and 5
  REQUIRE(knn.Propose(near4, config, rng, &d) == Status::kOk);
  CHECK(d.node == 4);
  CHECK(d.source == 3);  // extends its neighbour's positively rewarded action
  CHECK(d.action.x == doctest::Approx(0.2F));
}

}  // namespace
}  // namespace beckon

namespace beckon {
namespace {

template <std::size_t kCap>
struct GngOf {
  using type = Engine<GngModel<kCap>>;
  static constexpr std::size_t kCapacity = kCap;
};
template <std::size_t kCap>
struct KnnOf {
  using type = Engine<KnnModel<kCap>>;
  static constexpr std::size_t kCapacity = kCap;
};
using Gng4 = GngOf<4>;
using Gng100 = GngOf<100>;
using Knn4 = KnnOf<4>;
using Knn100 = KnnOf<100>;

TEST_CASE_TEMPLATE("models: the GNG and kNN learners at capacity 4 and 100 from the same templates", T, Gng4, Gng100,
                   Knn4, Knn100) {
  using E = typename T::type;
  static E engine;
  // Small radius: with only 4 entries for 3 gestures a larger neighbourhood mixes gestures,
  // which is the overlapping-data failure of the faithful rule, not what this test is about.
  EngineConfig config = test::UnitEngineConfig();
  config.learner.radius = Radius::kSmall;
  REQUIRE(engine.Init(config, 12) == Status::kOk);
  Rng rng(13);
  Descriptor exemplars[3];
  for (auto& x : exemplars) x = test::UniformDescriptor(rng);
  for (int i = 0; i < 600; ++i) {
    const Status s = engine.Pretrain(test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3)));
    CHECK((s == Status::kOk || s == Status::kCapacityExhausted));  // a full kNN memory refuses more
  }
  CHECK(engine.model().size() <= T::kCapacity);
  CHECK(engine.model().size() >= 2);
  const test::EpochErrors e = test::TeachEpochs(engine, rng, exemplars, 80, 30);
  CHECK(e.last < e.first);  // both learners learn at both capacities
  for (std::size_t i = 0; i < T::kCapacity; ++i) {
    if (!engine.model().alive(i)) continue;
    CHECK(std::isfinite(engine.model().actions().pose(i).x));
    CHECK(engine.model().actions().pose(i).theta > -kPi - 1e-6F);
    CHECK(engine.model().actions().pose(i).theta <= kPi + 1e-6F);
  }
}


// A table of four fresh entries with the given (pose, reward) for entries 1..3 (entry 0 fresh).
struct Table4 {
  ActionTable<4> table;
  LearnerConfig config;
  Rng rng{9};
  Table4() {
    for (std::size_t i = 0; i < 4; ++i) actions::ResetEntry(table.view(), i, config, rng);
  }
  void Set(std::size_t i, Pose p, Reward r) {
    table.view().pose[i] = p;
    table.view().reward[i] = r;
  }
  Decision Propose(NodeIndex s, const NodeIndex* members, std::size_t count) {
    return actions::Propose(table.view(), s, members, count, actions::ClusterHint{}, config, rng);
  }
};

TEST_CASE("learner: a step borrowed from a neighbour is recorded for s, the neighbour keeps its pose") {
  // Algorithm 2: the neighbour's pose is the base of s's step; the reward is s's.
  for (const Reward r : {Reward::kGood, Reward::kBad}) {
    CAPTURE(static_cast<int>(r));
    Table4 t;
    t.Set(1, Pose{0.3F, 0.4F, 0.0F}, Reward::kGood);  // Q 0.5 > Q of the fresh s (0)
    const NodeIndex members[] = {0, 1};
    const Decision d = t.Propose(0, members, 2);
    REQUIRE(d.branch == Branch::kExtend);
    CHECK(d.node == 0);
    CHECK(d.source == 1);
    CHECK(d.action.x == doctest::Approx(0.4F));  // (0.3, 0.4) + 0.1 (cos 0, sin 0)
    CHECK(d.action.y == doctest::Approx(0.4F));
    actions::Commit(t.table.view(), d, r, t.config);
    CHECK(t.table.pose(0).x == doctest::Approx(0.4F));
    CHECK(t.table.pose(0).y == doctest::Approx(0.4F));
    CHECK(t.table.reward(0) == r);
    CHECK(t.table.pose(1).x == 0.3F);  // the neighbour is untouched
    CHECK(t.table.pose(1).y == 0.4F);
    CHECK(t.table.reward(1) == Reward::kGood);
  }
}

TEST_CASE("learner: equal Q goes to s, then to the lowest index, whatever the member order") {
  // (0.3, 0.4) and (0.4, 0.3) have the same Q (x*x + y*y adds the same two products).
  SUBCASE("two neighbours tie: the lower index") {
    Table4 t;
    t.Set(1, Pose{0.3F, 0.4F, 0.5F}, Reward::kGood);
    t.Set(2, Pose{0.4F, 0.3F, -0.5F}, Reward::kGood);
    const NodeIndex members[] = {0, 2, 1};
    const Decision d = t.Propose(0, members, 3);
    CHECK(d.source == 1);
    CHECK(d.action.theta == 0.5F);
  }
  SUBCASE("s ties with a lower index: s") {
    Table4 t;
    t.Set(1, Pose{0.3F, 0.4F, 0.5F}, Reward::kGood);
    t.Set(3, Pose{0.4F, 0.3F, -0.5F}, Reward::kGood);
    const NodeIndex members[] = {3, 1};
    const Decision d = t.Propose(3, members, 2);
    CHECK(d.source == 3);
    CHECK(d.action.theta == -0.5F);
  }
  SUBCASE("a higher Q beats the tie") {
    Table4 t;
    t.Set(1, Pose{0.3F, 0.4F, 0.5F}, Reward::kGood);
    t.Set(2, Pose{0.4F, 0.3F, -0.5F}, Reward::kGood);
    t.Set(3, Pose{0.3F, 0.41F, 1.0F}, Reward::kGood);
    const NodeIndex members[] = {0, 1, 2, 3};
    CHECK(t.Propose(0, members, 4).source == 3);
  }
}

}  // namespace
}  // namespace beckon
