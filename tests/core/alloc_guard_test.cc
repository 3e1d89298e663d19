// Host only: zero heap allocations across 100,000 engine steps. Global operator new and
// delete are replaced by counting versions (the target's link-time heap guard covers the
// firmware build; see tools/size and port/mps2_an386).
#include <doctest/doctest.h>

#if BECKON_TEST_HOST
#include <atomic>
#include <cstdlib>
#include <new>

#include "beckon/engine.h"
#include "beckon/teacher.h"
#include "test_support.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements below pair malloc with free by design.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  if (g_counting.load()) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace beckon {
namespace {

TEST_CASE("allocation guard: 100,000 engine steps allocate nothing") {
  static GngEngine gng;
  static KnnEngine knn;
  REQUIRE(gng.Init(test::UnitEngineConfig(), 1) == Status::kOk);
  REQUIRE(knn.Init(test::UnitEngineConfig(), 1) == Status::kOk);
  Rng rng(2);
  Descriptor exemplars[3];
  for (auto& e : exemplars) e = test::UniformDescriptor(rng);

  // The counter itself works: a deliberate allocation is seen.
  g_counting = true;
  delete new int(3);
  g_counting = false;
  REQUIRE(g_allocations.load() == 1);
  g_allocations = 0;

  g_counting = true;
  long steps = 0;
  for (int i = 0; i < 300; ++i, ++steps) {
    const Descriptor xi = test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3));
    (void)gng.Pretrain(xi);
    (void)knn.Pretrain(xi);
  }
  Decision d;
  for (int i = 0; i < 100000; ++i, ++steps) {
    // Frames stream in; every 150th frame the window is decided on.
    (void)gng.PushFrame(Vec3(rng.Uniform01(), rng.Uniform01(), 2.0F));
    if (i % 150 == 149) {
      (void)gng.Decide(&d);
      (void)gng.Reward(1);
    }
    const auto g = static_cast<std::size_t>(i % 3);
    const Descriptor xi = test::ClusteredDescriptor(rng, exemplars, g);
    (void)gng.DecideOn(xi, &d);
    (void)gng.Reward(static_cast<int>(GoalReward(d, kTableIGoals[g], 0.1F)));
    (void)knn.DecideOn(xi, &d);
    (void)knn.Reward(static_cast<int>(GoalReward(d, kTableIGoals[g], 0.1F)));
  }
  g_counting = false;
  CHECK(steps >= 100000);
  CHECK(g_allocations.load() == 0);
  CHECK(gng.model().size() == kMaxNodes);
}

}  // namespace
}  // namespace beckon
#endif  // BECKON_TEST_HOST
