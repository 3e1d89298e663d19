// Spec §2: GNG invariants, growth, insertion and removal, at capacity 4 and 100.
#include <doctest/doctest.h>

#include <cstddef>
#include <type_traits>

#include "beckon/gng.h"
#include "beckon/rng.h"
#include "test_support.h"

namespace beckon {
namespace {

using Cap4 = std::integral_constant<std::size_t, 4>;
using Cap100 = std::integral_constant<std::size_t, 100>;

template <std::size_t kCap>
GngStepResult Feed(Gng<kCap>& g, const Descriptor& xi) {
  if (g.Seed(xi) != kNoNode) return {};
  const Nearest n = g.FindNearest(xi);
  return g.Step(xi, n);
}

TEST_CASE_TEMPLATE("gng: invariants after every step, uniform and clustered 20-D data", C, Cap4, Cap100) {
  constexpr std::size_t kCap = C::value;
  static Gng<kCap> g;  // static: a 100-node pool is ~13 KB, too big for a target test's stack
  Rng rng(7);
  Descriptor exemplars[3];
  for (auto& e : exemplars) e = test::UniformDescriptor(rng);
  for (int dataset = 0; dataset < 2; ++dataset) {
    CAPTURE(dataset);
    GngConfig config;
    config.lambda = 10;  // reach the cap quickly; the other parameters are the paper's
    REQUIRE(g.Init(config) == Status::kOk);
    int violations = 0;
    std::size_t max_size = 0;
    for (int step = 0; step < 1500; ++step) {
      const Descriptor xi = dataset == 0 ? test::UniformDescriptor(rng)
                                         : test::ClusteredDescriptor(rng, exemplars, rng.Below(3));
      (void)Feed(g, xi);
      violations += test::GngViolations(g);
      max_size = g.size() > max_size ? g.size() : max_size;
    }
    CHECK(violations == 0);
    CHECK(test::NeighbourAsymmetries(g) == 0);
    CHECK(max_size == kCap);  // grew to the cap and stayed within it
    CHECK(g.num_inputs() == 1498U);  // two inputs seeded the network
  }
}

TEST_CASE_TEMPLATE("gng: node count is 2 + floor(inputs / lambda) until the cap", C, Cap4, Cap100) {
  constexpr std::size_t kCap = C::value;
  static Gng<kCap> g;
  Rng rng(11);
  REQUIRE(g.Init(GngConfig{}) == Status::kOk);  // the paper's parameters, lambda = 100
  int mismatches = 0;
  int removals = 0;
  int steps = 0;
  while (steps < 11000) {
    const GngStepResult r = Feed(g, test::UniformDescriptor(rng));
    if (g.num_inputs() == 0) continue;  // seeding
    steps = static_cast<int>(g.num_inputs());
    removals += r.removed;
    std::size_t expected = 2U + g.num_inputs() / 100U;
    if (expected > kCap) expected = kCap;
    mismatches += g.size() == expected ? 0 : 1;
  }
  CHECK(removals == 0);
  CHECK(mismatches == 0);
  CHECK(g.size() == kCap);
}

TEST_CASE("gng: a new node lies halfway between q and f and takes over their edge") {
  Gng<4> g;
  GngConfig config;
  config.lambda = 1;  // insert on the first step
  REQUIRE(g.Init(config) == Status::kOk);
  const NodeIndex a = g.Seed(Descriptor::Zero());
  const NodeIndex b = g.Seed(Descriptor::Ones());
  REQUIRE(a == 0);
  REQUIRE(b == 1);
  CHECK(g.Seed(Descriptor::Constant(0.3F)) == kNoNode);  // two seeds only
  const Descriptor xi = Descriptor::Constant(0.1F);
  const Nearest n = g.FindNearest(xi);
  CHECK(n.s1 == a);
  CHECK(n.s2 == b);
  CHECK(n.d1_sq == doctest::Approx(20 * 0.01));
  const GngStepResult r = g.Step(xi, n);
  REQUIRE(r.inserted == 2);
  // a (q, the only node with error) and b (f) moved first; the new node is their midpoint.
  const Descriptor mid = (g.weight(a) + g.weight(b)) * 0.5F;
  CHECK(g.weight(2) == mid);
  CHECK(g.weight(a)[0] == doctest::Approx(0.005F));          // 0 + 0.05 (0.1 - 0)
  CHECK(g.weight(b)[0] == doctest::Approx(1.0F - 0.0006F * 0.9F));
  CHECK_FALSE(g.connected(a, b));
  CHECK(g.connected(a, 2));
  CHECK(g.connected(b, 2));
  CHECK(g.age(a, 2) == 0);
  CHECK(g.age(b, 2) == 0);
  // Errors: E_q = d^2 (1 - alpha), E_f = 0, E_r = (E_q + E_f) / 2, then all decay by (1 - beta).
  const float eq = n.d1_sq * 0.5F;
  CHECK(g.error(a) == doctest::Approx(eq * (1.0F - 0.0005F)));
  CHECK(g.error(b) == 0.0F);
  CHECK(g.error(2) == doctest::Approx(eq * 0.5F * (1.0F - 0.0005F)));
}

TEST_CASE("gng: an edge older than max_age dies, its isolated node goes, the slot is reused") {
  Gng<3> g;
  GngConfig config;
  config.lambda = 1;
  config.max_age = 3;
  REQUIRE(g.Init(config) == Status::kOk);
  REQUIRE(g.Seed(Descriptor::Zero()) == 0);
  REQUIRE(g.Seed(Descriptor::Ones()) == 1);
  REQUIRE(Feed(g, Descriptor::Constant(0.1F)).inserted == 2);  // r between 0 and 1
  REQUIRE(g.size() == 3);
  // Inputs near r: s1 = r, s2 = node 0. Edge r-1 ages by one per step and dies at age 4.
  const Descriptor xi = Descriptor::Constant(0.45F);
  for (int k = 1; k <= 3; ++k) {
    const Nearest n = g.FindNearest(xi);
    REQUIRE(n.s1 == 2);
    REQUIRE(n.s2 == 0);
    const GngStepResult r = g.Step(xi, n);
    CHECK(r.removed == 0);
    CHECK(g.age(2, 1) == k);
  }
  const Descriptor old_b = g.weight(1);
  const GngStepResult r = g.Step(xi, g.FindNearest(xi));
  CHECK(r.removed == 1);
  CHECK(r.inserted == 1);  // the pool had room again, so this lambda-step inserted into slot 1
  CHECK(g.size() == 3);
  CHECK(g.weight(1) != old_b);
  CHECK(test::GngViolations(g) == 0);
}

TEST_CASE("gng: at the cap nothing is inserted and adaptation continues") {
  Gng<4> g;
  GngConfig config;
  config.lambda = 1;
  REQUIRE(g.Init(config) == Status::kOk);
  Rng rng(3);
  for (int i = 0; i < 10; ++i) (void)Feed(g, test::UniformDescriptor(rng));
  REQUIRE(g.size() == 4);
  const Descriptor xi = test::UniformDescriptor(rng);
  const Nearest n = g.FindNearest(xi);
  const Descriptor before = g.weight(n.s1);
  const std::uint32_t inputs = g.num_inputs();
  const GngStepResult r = g.Step(xi, n);
  CHECK(r.inserted == kNoNode);
  CHECK(g.size() == 4);
  CHECK(g.num_inputs() == inputs + 1);
  CHECK((g.weight(n.s1) - xi).norm() < (before - xi).norm());
}

TEST_CASE("gng: error decay every step by default, only on insertion steps as an option") {
  for (int mode = 0; mode < 2; ++mode) {
    Gng<4> g;
    GngConfig config;
    config.lambda = 1000;
    config.decay = mode == 0 ? ErrorDecay::kEveryStep : ErrorDecay::kInsertionSteps;
    REQUIRE(g.Init(config) == Status::kOk);
    REQUIRE(g.Seed(Descriptor::Zero()) == 0);
    REQUIRE(g.Seed(Descriptor::Ones()) == 1);
    const Descriptor xi = Descriptor::Constant(0.9F);  // s1 = node 1
    (void)g.Step(xi, g.FindNearest(xi));
    const float e1 = g.error(1);
    const Descriptor xi0 = Descriptor::Constant(0.1F);  // s1 = node 0: node 1 only decays
    (void)g.Step(xi0, g.FindNearest(xi0));
    if (mode == 0) {
      CHECK(g.error(1) == doctest::Approx(e1 * 0.9995F));
      CHECK(g.error(1) < e1);
    } else {
      CHECK(g.error(1) == e1);
    }
  }
}

TEST_CASE("gng: config is validated and a bad config changes nothing") {
  Gng<4> g;
  REQUIRE(g.Init(GngConfig{}) == Status::kOk);
  REQUIRE(g.Seed(Descriptor::Zero()) == 0);
  GngConfig bad;
  bad.lambda = 0;
  CHECK(g.Init(bad) == Status::kInvalidConfig);
  bad = GngConfig{};
  bad.max_age = 254;
  CHECK(g.Init(bad) == Status::kInvalidConfig);
  bad = GngConfig{};
  bad.eps_b = 0.0F;
  CHECK(g.Init(bad) == Status::kInvalidConfig);
  CHECK(g.size() == 1);
  CHECK(g.config().lambda == 100U);
}

TEST_CASE("gng: DemoGNG removal option removes at most one isolated node per step") {
  static Gng<100> g;
  GngConfig config;
  config.lambda = 10;
  config.max_age = 5;
  config.removal = IsolatedRemoval::kOnePerStep;
  REQUIRE(g.Init(config) == Status::kOk);
  Rng rng(5);
  int violations = 0;
  int max_removed = 0;
  for (int i = 0; i < 3000; ++i) {
    const GngStepResult r = Feed(g, test::UniformDescriptor(rng));
    max_removed = r.removed > max_removed ? r.removed : max_removed;
    violations += test::GngViolations(g);
  }
  CHECK(violations == 0);
  CHECK(max_removed == 1);
  CHECK(g.size() >= 2);
}

}  // namespace
}  // namespace beckon
