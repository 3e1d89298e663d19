// Host only: zero heap allocations across 100,000 engine steps. Global operator new and
// delete are replaced by counting versions, and malloc / calloc / realloc / aligned_alloc /
// posix_memalign are wrapped at link time (tests/core/CMakeLists.txt: -Wl,--wrap), so an
// allocation the core makes directly (Eigen's aligned allocator, a stray std::malloc) is
// counted too. The target's link-time heap guard covers the firmware build (tests/target).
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
void Count() {
  if (g_counting.load()) ++g_allocations;
}
}  // namespace

// The C allocation functions, through the linker's --wrap: calls from every object linked
// into core_tests (the core library included) reach these first.
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  Count();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  Count();
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  Count();
  return __real_realloc(p, size);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __real_aligned_alloc(alignment, size);
}
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  Count();
  return __real_posix_memalign(p, alignment, size);
}
}

// The replacements below pair malloc with free by design.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  Count();
  // __real_malloc: this allocation is already counted once.
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace beckon {
namespace {

TEST_CASE("allocation guard: the counters see new and malloc") {
  g_allocations = 0;
  g_counting = true;
  // volatile: the compiler may not elide either pair (an optimised build drops a bare
  // `delete new int(3)`, which C++14 allows).
  int* volatile q = new int(3);
  delete q;
  void* volatile p = std::malloc(16);
  std::free(p);
  g_counting = false;
  CHECK(g_allocations.load() == 2);
  g_allocations = 0;
}

TEST_CASE("allocation guard: 100,000 engine steps allocate nothing") {
  static GngEngine gng;
  static KnnEngine knn;
  REQUIRE(gng.Init(test::UnitEngineConfig(), 1) == Status::kOk);
  REQUIRE(knn.Init(test::UnitEngineConfig(), 1) == Status::kOk);
  Rng rng(2);
  Descriptor exemplars[3];
  for (auto& e : exemplars) e = test::UniformDescriptor(rng);

  // Every call below must succeed: a refused call would do no work and allocate nothing.
  long failures = 0;
  const auto ok = [&failures](Status s) { failures += s == Status::kOk ? 0 : 1; };
  constexpr int kPretrain = 300;
  constexpr int kFrames = 100000;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < kPretrain; ++i) {
    const Descriptor xi = test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3));
    ok(gng.Pretrain(xi));
    ok(knn.Pretrain(xi));
  }
  Decision d;
  for (int i = 0; i < kFrames; ++i) {
    // Frames stream in; every 150th frame the window is decided on.
    ok(gng.PushFrame(Vec3(rng.Uniform01(), rng.Uniform01(), 2.0F)));
    if (i % 150 == 149) {
      ok(gng.Decide(&d));
      ok(gng.Reward(Reward::kGood));
    }
    const auto g = static_cast<std::size_t>(i % 3);
    const Descriptor xi = test::ClusteredDescriptor(rng, exemplars, g);
    ok(gng.DecideOn(xi, &d));
    ok(gng.Reward(GoalReward(d, kTableIGoals[g], 0.1F)));
    ok(knn.DecideOn(xi, &d));
    ok(knn.Reward(GoalReward(d, kTableIGoals[g], 0.1F)));
  }
  g_counting = false;
  CHECK(failures == 0);
  CHECK(g_allocations.load() == 0);
  // The engines did the work (counted by them, not by this loop): every pretraining sample
  // but the two seeds and every reward ran one GNG step (models.h: Commit adapts).
  const long decisions = kFrames + kFrames / 150;
  CHECK(gng.model().gng().num_inputs() == static_cast<std::uint32_t>(kPretrain - 2 + decisions));
  CHECK(knn.model().size() == static_cast<std::size_t>(kPretrain));
  CHECK(gng.model().size() == kMaxNodes);
}

}  // namespace
}  // namespace beckon
#endif  // BECKON_TEST_HOST
