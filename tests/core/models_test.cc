// docs/algorithm.md §2 (action phase): what the GNG-Q model does to the GNG and the action
// table when a reward comes in. Expected values are worked out by hand from §2's step order
// and §3's turtle-step rule.
#include <doctest/doctest.h>

#include <cstddef>

#include "beckon/engine.h"
#include "beckon/models.h"
#include "test_support.h"

namespace beckon {
namespace {

float MaxDiff(const Descriptor& a, const Descriptor& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST_CASE("GNG-Q: a reward runs one GNG step with the decision's s1 and s2, after the action step") {
  EngineConfig config = test::UnitEngineConfig();
  config.gng.eps_b = 0.5F;
  config.gng.eps_n = 0.25F;
  config.gng.beta = 0.0F;
  config.gng.lambda = 1000;
  static Engine<GngModel<4>> engine;
  REQUIRE(engine.Init(config, 1) == Status::kOk);
  REQUIRE(engine.Pretrain(Descriptor::Constant(0.2F)) == Status::kOk);  // seeds: no GNG step
  REQUIRE(engine.Pretrain(Descriptor::Constant(0.8F)) == Status::kOk);
  const Gng<4>& g = engine.model().gng();
  REQUIRE(g.size() == 2);
  REQUIRE(g.num_inputs() == 0U);

  Decision d;
  REQUIRE(engine.DecideOn(Descriptor::Constant(0.3F), &d) == Status::kOk);
  CHECK(d.node == 0);  // s1: 0.2 is nearer to 0.3 than 0.8
  CHECK(g.num_inputs() == 0U);  // deciding does not adapt
  CHECK(g.weight(0) == Descriptor::Constant(0.2F));
  CHECK_FALSE(g.connected(0, 1));

  REQUIRE(engine.Reward(Reward::kGood) == Status::kOk);
  CHECK(g.num_inputs() == 1U);
  CHECK(MaxDiff(g.weight(0), Descriptor::Constant(0.25F)) < 1e-6F);   // 0.2 + 0.5 (0.3 - 0.2)
  CHECK(MaxDiff(g.weight(1), Descriptor::Constant(0.675F)) < 1e-6F);  // 0.8 + 0.25 (0.3 - 0.8)
  CHECK(g.error(0) == doctest::Approx(0.2F));                          // 20 x 0.1^2
  CHECK(g.error(1) == 0.0F);
  CHECK(g.age(0, 1) == 1);  // linked at 0, aged once as an edge of s1
  // The action step ran on s1 first: a fresh node's first +1 step, (0, 0, 0) + 0.1 at 0 rad.
  CHECK(engine.model().actions().pose(0).x == doctest::Approx(0.1F));
  CHECK(engine.model().actions().reward(0) == Reward::kGood);
}

TEST_CASE("GNG-Q: nodes the GNG inserts start fresh, removed nodes lose their action") {
  // A small, fast-changing network (insert every 3 inputs, edges die after 2) taught with
  // random rewards; random initial headings, so a fresh start is visible in theta too.
  GngConfig gng;
  gng.lambda = 3;
  gng.max_age = 2;
  LearnerConfig learner;
  learner.init_heading = InitHeading::kRandom;
  static GngModel<6> model;
  Rng rng(11);
  Rng data(12);
  REQUIRE(model.Init(gng, learner, rng) == Status::kOk);
  int insertions = 0;
  int removals_of_learned = 0;
  int stale = 0;
  for (int step = 0; step < 600; ++step) {
    bool was_alive[6];
    Pose was_pose[6];
    Reward was_reward[6];
    for (std::size_t i = 0; i < 6; ++i) {
      was_alive[i] = model.alive(i);
      was_pose[i] = model.actions().pose(i);
      was_reward[i] = model.actions().reward(i);
    }
    const Descriptor xi = test::UniformDescriptor(data);
    Decision d;
    REQUIRE(model.Propose(xi, learner, rng, &d) == Status::kOk);
    const Reward r = data.Uniform01() < 0.7F ? Reward::kGood : Reward::kBad;
    model.Commit(xi, d, r, learner, rng);
    for (std::size_t i = 0; i < 6; ++i) {
      const Pose& p = model.actions().pose(i);
      const bool fresh = p.x == 0.0F && p.y == 0.0F && model.actions().reward(i) == Reward::kUnset &&
                         model.actions().step(i) == learner.step_len && model.actions().stamp(i) == 0U;
      if (!model.alive(i)) {
        stale += fresh ? 0 : 1;
        if (was_alive[i] && was_reward[i] != Reward::kUnset) ++removals_of_learned;
      } else if (!was_alive[i] && model.size() > 2) {  // inserted (not a seed)
        ++insertions;
        stale += fresh ? 0 : 1;
        stale += p.theta != was_pose[i].theta ? 0 : 1;  // a new draw, not the slot's old heading
      }
    }
  }
  CHECK(stale == 0);
  CHECK(insertions > 0);           // the run exercised both paths
  CHECK(removals_of_learned > 0);
}

}  // namespace
}  // namespace beckon
