// docs/algorithm.md §2: GNG invariants, growth, insertion and removal, at capacity 4 and 100.
#include <doctest/doctest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "beckon/distance.h"
#include "beckon/gng.h"
#include "beckon/rng.h"
#include "test_support.h"

#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
#include "../../core/src/gng_lanes.h"  // the kernels themselves, to test every width on this CPU
#define BECKON_TEST_LANES 1
#endif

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

// The reference, written apart from the production searches (gng.cc's scan and the lane
// kernels) so that a tie or distance bug in them cannot pass by being copied here:
//  - the distance term by term, in the order distance.h fixes for every path: lane l sums
//    the squared differences of components l, l + 4, l + 8, ..., then (lane 0 + lane 1) +
//    (lane 2 + lane 3); always in full (the searches may stop a distance early);
//  - the nodes ranked by the pair (distance, slot), lowest first: s1 and s2 are the first two
//    ranks, so of equal distances the lower slot ranks first. A distance that is not below
//    +inf (inf, NaN) is not ranked.
float ReferenceSquaredDistance(const Descriptor& a, const Descriptor& b) {
  float lane[4] = {0.0F, 0.0F, 0.0F, 0.0F};
  for (std::size_t k = 0; k < kDescriptorDim; ++k) {
    const float d = a(static_cast<Eigen::Index>(k)) - b(static_cast<Eigen::Index>(k));
    lane[k % 4] += d * d;
  }
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

struct Ranked {
  float d;
  std::size_t slot;
};

// a ranks ahead of b: nearer, or as near and in a lower slot.
bool Before(const Ranked& a, const Ranked& b) { return a.d < b.d || (a.d == b.d && a.slot < b.slot); }

template <std::size_t kCap>
Nearest ReferenceNearest(const Gng<kCap>& g, const Descriptor& xi) {
  Ranked ranked[kCap];
  std::size_t n = 0;
  for (std::size_t slot = 0; slot < kCap; ++slot) {
    if (!g.alive(slot)) continue;
    const float d = ReferenceSquaredDistance(xi, g.weight(slot));
    if (d < std::numeric_limits<float>::infinity()) ranked[n++] = Ranked{d, slot};
  }
  for (std::size_t i = 1; i < n; ++i) {  // insertion sort by rank
    for (std::size_t j = i; j > 0 && Before(ranked[j], ranked[j - 1]); --j) {
      const Ranked t = ranked[j];
      ranked[j] = ranked[j - 1];
      ranked[j - 1] = t;
    }
  }
  Nearest want;
  if (n >= 1) {
    want.s1 = static_cast<NodeIndex>(ranked[0].slot);
    want.d1_sq = ranked[0].d;
  }
  if (n >= 2) {
    want.s2 = static_cast<NodeIndex>(ranked[1].slot);
    want.d2_sq = ranked[1].d;
  }
  return want;
}

std::uint32_t Bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

bool Same(const Nearest& a, const Nearest& b) {
  return a.s1 == b.s1 && a.s2 == b.s2 && Bits(a.d1_sq) == Bits(b.d1_sq) && Bits(a.d2_sq) == Bits(b.d2_sq);
}

// Every search path: FindNearest (the kernel this CPU runs), the scalar Cortex-M search, and
// on x86-64 each vector kernel this CPU can execute. Returns the number that differ from
// `want` (by default the reference's answer).
template <std::size_t kCap>
int SearchMismatches(const Gng<kCap>& g, const Descriptor& xi, const Nearest& want) {
  int bad = 0;
  bad += Same(g.FindNearest(xi), want) ? 0 : 1;
  bad += Same(gng::FindNearestScalar(g.view(), xi), want) ? 0 : 1;
#ifdef BECKON_TEST_LANES
  const ConstGngView v = g.view();
  const bool runs[3] = {__builtin_cpu_supports("avx512f") != 0, __builtin_cpu_supports("avx2") != 0, true};
  const gng::lanes::Kernel kernels[3] = {gng::lanes::Nearest16, gng::lanes::Nearest8, gng::lanes::Nearest4};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!runs[k]) continue;
    float dist[NodeStride(kCap)];
    gng::lanes::Result r{};
    kernels[k](xi.data(), v.weight, v.alive, v.stride, dist, &r);
    Nearest n;
    if (r.s1 >= 0) n = Nearest{static_cast<NodeIndex>(r.s1), kNoNode, r.d1, 0.0F};
    if (r.s2 >= 0) {
      n.s2 = static_cast<NodeIndex>(r.s2);
      n.d2_sq = r.d2;
    }
    bad += Same(n, want) ? 0 : 1;
  }
#endif
  return bad;
}

template <std::size_t kCap>
int SearchMismatches(const Gng<kCap>& g, const Descriptor& xi) {
  return SearchMismatches(g, xi, ReferenceNearest(g, xi));
}

TEST_CASE_TEMPLATE("gng: every nearest-node search gives the reference's nodes and bits, ties included", C, Cap4,
                   Cap100) {
  constexpr std::size_t kCap = C::value;
  static Gng<kCap> g;
  Rng rng(23);
  GngConfig config;
  config.lambda = 10;
  REQUIRE(g.Init(config) == Status::kOk);
  int bad = SearchMismatches(g, test::UniformDescriptor(rng));  // empty: no s1, no s2
  (void)g.Seed(test::UniformDescriptor(rng));
  bad += SearchMismatches(g, test::UniformDescriptor(rng));  // one node: no s2
  int checked = 0;
  for (int step = 0; step < 1200; ++step) {
    const Descriptor xi = test::UniformDescriptor(rng);
    bad += SearchMismatches(g, xi);
    (void)Feed(g, xi);
    ++checked;
    if (step % 100 == 99 && g.size() >= 4) {
      // Plant ties: copy one node's weight onto another, then query at it and between.
      std::size_t a = rng.Below(static_cast<std::uint32_t>(kCap));
      std::size_t b = rng.Below(static_cast<std::uint32_t>(kCap));
      while (!g.alive(a)) a = (a + 1) % kCap;
      while (!g.alive(b) || b == a) b = (b + 1) % kCap;
      gng::SetWeight(g.view(), b, g.weight(a));
      bad += SearchMismatches(g, g.weight(a));                       // d1 == d2 == 0
      bad += SearchMismatches(g, (g.weight(a) + xi) * 0.5F);         // d1 == d2 > 0
      bad += SearchMismatches(g, g.weight(a) + Descriptor::Constant(0.01F));
      checked += 3;
    }
  }
  CHECK(checked > 1200);
  CHECK(bad == 0);
  CHECK(g.size() == kCap);
}

// Known answers, worked out by hand: the network grown to its cap, every node moved far away
// (component 0 at 1000 + slot: distances about 10^6, all different), then a few nodes put
// at small whole-number offsets from the query, so every distance is exact. Slots 1 and
// kCap - 1 lie in different blocks of 16 at capacity 100.
template <std::size_t kCap>
void MoveAllFar(Gng<kCap>& g, float first) {
  for (std::size_t i = 0; i < kCap; ++i) {
    Descriptor w = Descriptor::Zero();
    w(0) = first + static_cast<float>(i);
    gng::SetWeight(g.view(), i, w);
  }
}

template <std::size_t kCap>
void MoveNode(Gng<kCap>& g, std::size_t slot, float c0, float c7) {
  Descriptor w = Descriptor::Zero();
  w(0) = c0;
  w(7) = c7;
  gng::SetWeight(g.view(), slot, w);
}

Nearest Want(std::size_t s1, float d1, std::size_t s2, float d2) {
  return Nearest{static_cast<NodeIndex>(s1), static_cast<NodeIndex>(s2), d1, d2};
}

TEST_CASE_TEMPLATE("gng: known nearest nodes, ties to the lower slot, for the reference and every search", C, Cap4,
                   Cap100) {
  constexpr std::size_t kCap = C::value;
  constexpr std::size_t kLast = kCap - 1;
  static Gng<kCap> g;
  Rng rng(29);
  GngConfig config;
  config.lambda = 10;
  REQUIRE(g.Init(config) == Status::kOk);
  for (int step = 0; step < 2000 && g.size() < kCap; ++step) (void)Feed(g, test::UniformDescriptor(rng));
  REQUIRE(g.size() == kCap);
  const Descriptor q = Descriptor::Zero();
  int bad = 0;
  int reference_bad = 0;
  auto expect = [&](const char* what, const Nearest& want) {
    CAPTURE(what);
    const Nearest ref = ReferenceNearest(g, q);
    const bool ref_ok = Same(ref, want);
    CHECK_MESSAGE(ref_ok, "reference: s1 ", ref.s1, " d1 ", ref.d1_sq, " s2 ", ref.s2, " d2 ", ref.d2_sq);
    reference_bad += ref_ok ? 0 : 1;
    const int m = SearchMismatches(g, q, want);
    CHECK(m == 0);
    bad += m;
  };
  // Far nodes only: the two lowest slots are nearest (1000^2 = 10^6 and 1001^2, exact).
  MoveAllFar(g, 1000.0F);
  expect("far only", Want(0, 1.0e6F, 1, 1002001.0F));
  // A unique nearest, then a tie for second place: the lower slot is s2.
  MoveNode(g, kLast, 0.0F, 1.0F);  // 1
  MoveNode(g, 1, 2.0F, 0.0F);      // 4
  MoveNode(g, 2, 0.0F, -2.0F);     // 4
  expect("tie for s2", Want(kLast, 1.0F, 1, 4.0F));
  // A tie for first place between the last slot and slot 1: s1 is slot 1, s2 the last slot.
  MoveNode(g, kLast, 0.0F, 2.0F);  // 4
  MoveNode(g, 2, 3.0F, 0.0F);      // 9
  expect("tie for s1", Want(1, 4.0F, kLast, 4.0F));
  // Three at the query itself: the two lowest of them.
  MoveNode(g, kLast, 0.0F, 0.0F);
  MoveNode(g, 2, 0.0F, 0.0F);
  MoveNode(g, 1, 0.0F, 0.0F);
  expect("three at distance 0", Want(1, 0.0F, 2, 0.0F));
  // Components in different lanes: (1^2 + 1^2) in lanes 0 and 3; 2 beats slot 1's 3^2.
  MoveAllFar(g, 1000.0F);
  MoveNode(g, kLast, 1.0F, 1.0F);  // 2
  MoveNode(g, 1, 3.0F, 0.0F);      // 9
  expect("lanes 0 and 3", Want(kLast, 2.0F, 1, 9.0F));
  CHECK(reference_bad == 0);
  CHECK(bad == 0);
}

#ifdef BECKON_TEST_LANES
// The host's step 4 and step 8 kernels against the scalar update, bit for bit, on three
// blocks (48 nodes): the winner gets w + eps_b * (x - w), the nodes of its row
// w + eps_n * (x - w), the others keep their bits (-0 included).
TEST_CASE("gng: every width's move and decay kernels give the scalar update's bits") {
  const bool runs[3] = {__builtin_cpu_supports("avx512f") != 0, __builtin_cpu_supports("avx2") != 0, true};
  const gng::lanes::MoveKernel moves[3] = {gng::lanes::Move16, gng::lanes::Move8, gng::lanes::Move4};
  const gng::lanes::ScaleKernel scales[3] = {gng::lanes::Scale16, gng::lanes::Scale8, gng::lanes::Scale4};
  constexpr std::size_t kNodes = 48;
  constexpr std::size_t kFloats = kDescriptorDim * kNodes;
  Rng rng(5);
  int bad = 0;
  int moved = 0;
  for (int round = 0; round < 200; ++round) {
    float w[kFloats];
    for (float& f : w) f = rng.Uniform(-2.0F, 2.0F);
    w[static_cast<std::size_t>(round) % kFloats] = -0.0F;
    const Descriptor x = test::UniformDescriptor(rng);
    // Sparse rows (a GNG node's degree), an empty one, and one block left without a node.
    std::uint32_t row[2] = {0U, 0U};
    for (int e = 0; e < round % 9; ++e) {
      const std::uint32_t j = rng.Below(round % 4 == 0 ? 32U : static_cast<std::uint32_t>(kNodes));
      row[j / 32U] |= 1U << (j % 32U);
    }
    const std::size_t winner = rng.Below(static_cast<std::uint32_t>(kNodes));
    const float eps_b = 0.05F;
    const float eps_n = round % 5 == 0 ? 0.0F : 0.0006F;
    float want[kFloats];
    for (std::size_t i = 0; i < kNodes; ++i) {
      const bool moving = i == winner || ((row[i / 32U] >> (i % 32U)) & 1U) != 0U;
      moved += moving ? 1 : 0;
      const float rate = i == winner ? eps_b : eps_n;
      for (std::size_t k = 0; k < kDescriptorDim; ++k) {
        const std::size_t at = gng::ColumnOffset(i) + k * 16U;
        want[at] = moving ? w[at] + rate * (x[static_cast<Eigen::Index>(k)] - w[at]) : w[at];
      }
    }
    const std::size_t n = 1U + rng.Below(static_cast<std::uint32_t>(kFloats));  // with and without a tail
    float want_scaled[kFloats];
    for (std::size_t i = 0; i < kFloats; ++i) want_scaled[i] = i < n ? w[i] * 0.9995F : w[i];
    for (std::size_t k = 0; k < 3; ++k) {
      if (!runs[k]) continue;
      float got[kFloats];
      std::memcpy(got, w, sizeof got);
      moves[k](got, x.data(), row, kNodes, winner, eps_b, eps_n);
      bad += std::memcmp(got, want, sizeof got) == 0 ? 0 : 1;
      std::memcpy(got, w, sizeof got);
      scales[k](got, n, 0.9995F);
      bad += std::memcmp(got, want_scaled, sizeof got) == 0 ? 0 : 1;
    }
  }
  CHECK(moved > 500);
  CHECK(bad == 0);
}
#endif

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

TEST_CASE("gng: one-per-step removal skips its scan only when it would find nothing") {
  // Twin networks on the same inputs; the second is told before every step that an isolated
  // node may exist, so it scans every time. Any step whose skipped scan would have removed a
  // node makes the twins differ.
  static Gng<40> skipping;
  static Gng<40> scanning;
  GngConfig config;
  config.lambda = 7;
  config.max_age = 4;  // many edge deaths
  config.removal = IsolatedRemoval::kOnePerStep;
  REQUIRE(skipping.Init(config) == Status::kOk);
  REQUIRE(scanning.Init(config) == Status::kOk);
  Rng rng(11);
  int removed = 0;
  int skipped = 0;
  int differ = 0;
  for (int i = 0; i < 4000; ++i) {
    const Descriptor xi = test::UniformDescriptor(rng);
    skipped += (*skipping.view().isolation_pending == 0U && skipping.size() > 2) ? 1 : 0;
    *scanning.view().isolation_pending = 1U;
    const GngStepResult a = Feed(skipping, xi);
    const GngStepResult b = Feed(scanning, xi);
    removed += a.removed;
    differ += (a.removed != b.removed || skipping.size() != scanning.size()) ? 1 : 0;
    for (std::size_t j = 0; j < 40; ++j) {
      differ += skipping.alive(j) != scanning.alive(j) ? 1 : 0;
      if (skipping.alive(j) && scanning.alive(j)) differ += skipping.weight(j) != scanning.weight(j) ? 1 : 0;
    }
  }
  CHECK(differ == 0);
  CHECK(removed > 0);   // the rule was exercised
  CHECK(skipped > 100);  // and the scan was skipped often
  CHECK(test::GngViolations(skipping) == 0);
}

// Builds a network by hand through the view: node i at Constant(w) with error e.
template <std::size_t kCap>
void Place(Gng<kCap>& g, std::size_t i, float w, float e) {
  const GngView v = g.view();
  gng::SetWeight(v, i, Descriptor::Constant(w));
  v.alive[i] = 1U;
  v.error[i] = e;
  ++*v.count;
}
template <std::size_t kCap>
void Connect(Gng<kCap>& g, std::size_t a, std::size_t b, std::uint8_t age) {
  g.view().age[gng::EdgeIndex(a, b)] = age;
  gng::RebuildAdjacency(g.view());
}

TEST_CASE("gng: q is the node of largest error, f its neighbour of largest error, not the runner-up overall") {
  // Chain 0 - 1 - 2 - 3 - 4 at 0, .3, .5, .7, 1 with errors 4.8, 1, 5, 3, 4.5: q = 2 and
  // f = 3 (node 0 and node 4 have more error than 3 but are not q's neighbours).
  Gng<8> g;
  GngConfig config;
  config.lambda = 1;
  config.eps_n = 0.0F;  // the neighbours stay where they are: w_r is exact
  config.beta = 0.0F;
  REQUIRE(g.Init(config) == Status::kOk);
  const float w[] = {0.0F, 0.3F, 0.5F, 0.7F, 1.0F};
  const float e[] = {4.8F, 1.0F, 5.0F, 3.0F, 4.5F};
  for (std::size_t i = 0; i < 5; ++i) Place(g, i, w[i], e[i]);
  for (std::size_t i = 0; i + 1 < 5; ++i) Connect(g, i, i + 1, 0);
  REQUIRE(test::GngViolations(g) == 0);
  const Descriptor xi = Descriptor::Constant(0.3F);  // on node 1: s1 = 1 (no error added), s2 = 2
  const Nearest n = g.FindNearest(xi);
  REQUIRE(n.s1 == 1);
  REQUIRE(n.s2 == 2);
  const GngStepResult r = g.Step(xi, n);
  REQUIRE(r.inserted == 5);  // the lowest free slot
  CHECK((g.weight(5) - Descriptor::Constant(0.6F)).cwiseAbs().maxCoeff() < 1e-6F);  // (0.5 + 0.7) / 2
  CHECK_FALSE(g.connected(2, 3));
  CHECK(g.connected(2, 5));
  CHECK(g.connected(3, 5));
  CHECK(g.error(2) == doctest::Approx(2.5F));  // 5 (1 - alpha)
  CHECK(g.error(3) == doctest::Approx(1.5F));  // 3 (1 - alpha)
  CHECK(g.error(5) == doctest::Approx(2.0F));  // (2.5 + 1.5) / 2
  CHECK(g.error(0) == doctest::Approx(4.8F));
  CHECK(g.error(4) == doctest::Approx(4.5F));
  CHECK(test::GngViolations(g) == 0);
}

TEST_CASE("gng: one step that kills several edges removes every node it isolates (kAll), one (kOnePerStep)") {
  // A star: hub 0 with leaves 1, 2, 3, every edge at max_age. An input near the hub and leaf
  // 1 refreshes 0 - 1 and ages the other two past max_age: leaves 2 and 3 are isolated.
  for (const IsolatedRemoval removal : {IsolatedRemoval::kAll, IsolatedRemoval::kOnePerStep}) {
    CAPTURE(static_cast<int>(removal));
    Gng<8> g;
    GngConfig config;
    config.lambda = 1000;
    config.max_age = 3;
    config.removal = removal;
    REQUIRE(g.Init(config) == Status::kOk);
    const float w[] = {0.0F, 0.1F, 0.9F, -0.9F};
    for (std::size_t i = 0; i < 4; ++i) Place(g, i, w[i], 0.0F);
    for (std::size_t leaf = 1; leaf < 4; ++leaf) Connect(g, 0, leaf, 3);
    const Descriptor xi = Descriptor::Constant(0.02F);
    const Nearest n = g.FindNearest(xi);
    REQUIRE(n.s1 == 0);
    REQUIRE(n.s2 == 1);
    const GngStepResult r = g.Step(xi, n);
    CHECK(g.age(0, 1) == 1);  // refreshed to 0, then aged
    CHECK_FALSE(g.connected(0, 2));
    CHECK_FALSE(g.connected(0, 3));
    if (removal == IsolatedRemoval::kAll) {
      CHECK(r.removed == 2);
      CHECK(g.size() == 2);
      CHECK_FALSE(g.alive(2));
      CHECK_FALSE(g.alive(3));
    } else {  // DemoGNG: the first isolated node in slot order, the other waits
      CHECK(r.removed == 1);
      CHECK(g.size() == 3);
      CHECK_FALSE(g.alive(2));
      CHECK(g.alive(3));
      // The next step kills no edge, and still removes the one that waited.
      const GngStepResult next = g.Step(xi, g.FindNearest(xi));
      CHECK(next.removed == 1);
      CHECK_FALSE(g.alive(3));
      CHECK(g.size() == 2);
    }
    CHECK(test::GngViolations(g) == 0);
  }
}

}  // namespace
}  // namespace beckon
