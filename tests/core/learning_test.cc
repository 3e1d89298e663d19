// docs/algorithm.md §6 end to end on a synthetic ideal dataset: three random exemplars, +-5 %
// uniform multiplicative noise, 250 samples per type split 100 / 150 (pretraining / learning), 50
// GNG pretraining epochs, 250 action-learning epochs, large neighbourhood. Host only: about 130,000
// engine steps per run take minutes under QEMU.
#include <doctest/doctest.h>

#if BECKON_TEST_HOST
#include <cstdio>

#include "beckon/engine.h"
#include "beckon/teacher.h"
#include "test_support.h"

namespace beckon {
namespace {

constexpr std::size_t kPerType = 250;
constexpr std::size_t kPretrainPerType = 100;
constexpr std::size_t kSamples = kPerType * kPaperGestures;

struct Sample {
  Descriptor xi;
  std::size_t type;
};

// Returns the last epoch's mean error per type.
void RunIdeal(std::uint64_t seed, Radius radius, float final_error[kPaperGestures], float* cumulative) {
  static Sample pretrain[kPretrainPerType * kPaperGestures];
  static Sample learn[(kPerType - kPretrainPerType) * kPaperGestures];
  static GngEngine engine;
  Rng rng(seed);
  Descriptor exemplars[kPaperGestures];
  for (auto& e : exemplars) e = test::UniformDescriptor(rng);
  std::size_t np = 0;
  std::size_t nl = 0;
  for (std::size_t g = 0; g < kPaperGestures; ++g) {
    for (std::size_t i = 0; i < kPerType; ++i) {
      const Sample s{test::ClusteredDescriptor(rng, exemplars, g), g};
      if (i < kPretrainPerType) pretrain[np++] = s; else learn[nl++] = s;
    }
  }
  EngineConfig config = test::UnitEngineConfig();
  config.learner.radius = radius;
  REQUIRE(engine.Init(config, seed) == Status::kOk);
  static std::size_t order[kSamples];
  for (int epoch = 0; epoch < 50; ++epoch) {
    for (std::size_t i = 0; i < np; ++i) order[i] = i;
    Shuffle(order, np, rng);
    for (std::size_t i = 0; i < np; ++i) REQUIRE(engine.Pretrain(pretrain[order[i]].xi) == Status::kOk);
  }
  *cumulative = 0.0F;
  for (int epoch = 0; epoch < 250; ++epoch) {
    for (std::size_t i = 0; i < nl; ++i) order[i] = i;
    Shuffle(order, nl, rng);
    float sum[kPaperGestures] = {};
    for (std::size_t i = 0; i < nl; ++i) {
      const Sample& s = learn[order[i]];
      sum[s.type] += test::TeachOnce(engine, s.xi, kTableIGoals[s.type]);
    }
    for (std::size_t g = 0; g < kPaperGestures; ++g) {
      const float mean = sum[g] / static_cast<float>(kPerType - kPretrainPerType);
      *cumulative += mean;
      final_error[g] = mean;
    }
  }
}

TEST_CASE("learning: ideal data, large neighbourhood - every type within 0.2 in at least 4 of 5 runs" *
          doctest::test_suite("slow")) {
  int good_runs = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    float final_error[kPaperGestures];
    float ce = 0.0F;
    RunIdeal(seed, Radius::kLarge, final_error, &ce);
    std::printf("  ideal/large seed %llu: final %.3f %.3f %.3f, cumulative %.1f\n",
                static_cast<unsigned long long>(seed), static_cast<double>(final_error[0]),
                static_cast<double>(final_error[1]), static_cast<double>(final_error[2]), static_cast<double>(ce));
    bool ok = true;
    for (float e : final_error) ok = ok && e <= 0.2F;
    good_runs += ok ? 1 : 0;
  }
  CHECK(good_runs >= 4);
}

}  // namespace
}  // namespace beckon
#endif  // BECKON_TEST_HOST
