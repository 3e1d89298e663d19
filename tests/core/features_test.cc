// The learner's units as features (features.h): what each config needs, the combinations the
// config refuses, and images saved before the learner seam that still load.
#include <doctest/doctest.h>

#include <cstring>

#include "beckon/engine.h"
#include "beckon/features.h"
#include "beckon/model_image.h"

#include "model_image_patch.h"

namespace beckon {
namespace {

constexpr FeatureSet B(Feature f) { return Bit(f); }

TEST_CASE("features: the paper's config needs none; each unit's config names its feature") {
  CHECK(RequiredFeatures(LearnerConfig{}) == 0U);
  CHECK(RequiredFeatures(EngineConfig{}) == 0U);
  CHECK(RequiredFeatures(FewRewardsLearner()) ==
        (B(Feature::kMonotone) | B(Feature::kRegion) | B(Feature::kShown) | B(Feature::kWalk) | B(Feature::kTaught)));
  LearnerConfig walk = WithFewRewardsWalk(FewRewardsLearner());
  walk.search = HeadingSearch::kAlternate;
  CHECK(walk.Validate() == Status::kOk);
  CHECK(RequiredFeatures(walk) ==
        (B(Feature::kMonotone) | B(Feature::kAlternate) | B(Feature::kSteps) | B(Feature::kWalk) | B(Feature::kTaught)));
  LearnerConfig l;
  l.spread = Spread::kNeighbours;
  CHECK(RequiredFeatures(l) == (B(Feature::kWalk) | B(Feature::kAdopt)));
  l.spread = Spread::kComponent;
  CHECK(RequiredFeatures(l) == (B(Feature::kWalk) | B(Feature::kAdopt)));
  l.spread = Spread::kNearest;
  CHECK(RequiredFeatures(l) ==
        (B(Feature::kWalk) | B(Feature::kTaught) | B(Feature::kNearest) | B(Feature::kStatistics)));
  l.spread = Spread::kShared;
  CHECK(RequiredFeatures(l) ==
        (B(Feature::kWalk) | B(Feature::kTaught) | B(Feature::kNearest) | B(Feature::kStatistics) | B(Feature::kShare)));
  l = LearnerConfig{};
  l.step_shrink = 0.5F;  // one factor is enough
  CHECK(RequiredFeatures(l) == B(Feature::kSteps));
  l = LearnerConfig{};
  l.search = HeadingSearch::kRegion;  // without a spread: no refused-end base
  l.world_half_extent = kTurtlesimHalfExtent;
  CHECK(RequiredFeatures(l) == B(Feature::kRegion));
  EngineConfig e;
  e.descriptor.kind = DescriptorKind::kStatistics;
  e.descriptor.evolution = Evolution::kPeronaMalik;
  CHECK(RequiredFeatures(e) == (B(Feature::kStatistics) | B(Feature::kPeronaMalik)));
}

TEST_CASE("features: every feature has its own name, and this build has them all") {
  for (unsigned i = 0; i < kFeatureCount; ++i) {
    const char* name = FeatureName(FeatureAt(i));
    CHECK(std::strcmp(name, "?") != 0);
    for (unsigned j = 0; j < i; ++j) CHECK(std::strcmp(name, FeatureName(FeatureAt(j))) != 0);
    CHECK((kCompiledFeatures & Bit(FeatureAt(i))) != 0U);  // the host and the test images: all
  }
  CHECK(std::strcmp(StatusName(Status::kUnsupportedFeature), "unsupported-feature") == 0);
}

TEST_CASE("features: the region search refuses the fields it does not use, the walk the region's") {
  LearnerConfig region = FewRewardsLearner();
  REQUIRE(region.Validate() == Status::kOk);
  CHECK(WithoutUnusedFields(region).step_max == region.step_max);
  auto refused = [](LearnerConfig l) { return l.Validate() == Status::kInvalidConfig; };
  LearnerConfig l = region;
  l.delta_max_rad = 1.5707964F;  // a heading: the region search has none
  CHECK(refused(l));
  CHECK(WithoutUnusedFields(l).Validate() == Status::kOk);
  l = region;
  l.step_growth = 1.5F;
  CHECK(refused(l));
  l = region;
  l.step_shrink = 0.5F;
  CHECK(refused(l));
  l = region;
  l.step_max = 4.0F;
  CHECK(refused(l));
  l = region;
  l.strict_q = true;  // the neighbourhood's members are not candidates of a box
  CHECK(refused(l));
  l = region;
  l.medium = MediumRule::kEdgeMean;
  CHECK(refused(l));
  l = LearnerConfig{};
  l.region_settle = 0.3F;  // the region's settings without the region search
  CHECK(refused(l));
  l = LearnerConfig{};
  l.region_widen = 8.0F;
  CHECK(refused(l));
  CHECK(WithoutUnusedFields(l).Validate() == Status::kOk);
  // The walk's own fields stay the walk's.
  l = WithFewRewardsWalk(LearnerConfig{});
  CHECK(l.Validate() == Status::kOk);
  CHECK(WithoutUnusedFields(l).delta_max_rad == l.delta_max_rad);
  // Engine::Init refuses and changes nothing.
  static Engine<GngModel<4>> e;
  EngineConfig c;
  REQUIRE(e.Init(c, 1) == Status::kOk);
  c.learner = region;
  c.learner.step_growth = 2.0F;
  CHECK(e.Init(c, 2) == Status::kInvalidConfig);
  CHECK(e.config().learner.search == HeadingSearch::kRandom);
}

// Patches a float of the config section and makes the image consistent again (config hash, CRC).
void PatchConfigFloat(std::uint8_t* image, std::size_t size, std::size_t config_offset, float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  for (unsigned k = 0; k < 4; ++k) image[kModelImageHeaderBytes + config_offset + k] = static_cast<std::uint8_t>(u >> (8U * k));
  test::ResealPatchedConfig(image, size);
}

TEST_CASE("features: a region image saved with the walk's fields (before the seam) loads, the model the same") {
  // Before the learner seam the few-rewards preset kept the walk it replaced in its config:
  // delta_max 90 deg, steps x1.5 / x0.5 up to 4. The region search never read them.
  static Engine<GngModel<8>> a;
  static Engine<GngModel<8>> b;
  static std::uint8_t saved[ModelImageCapacity<GngModel<8>>()];
  static std::uint8_t old[ModelImageCapacity<GngModel<8>>()];
  static std::uint8_t again[ModelImageCapacity<GngModel<8>>()];
  EngineConfig c;
  c.learner = FewRewardsLearner();
  REQUIRE(a.Init(c, 3) == Status::kOk);
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    Descriptor xi;
    for (Eigen::Index k = 0; k < xi.size(); ++k) xi[k] = rng.Uniform01();
    REQUIRE(a.Pretrain(xi) == Status::kOk);
  }
  for (int i = 0; i < 30; ++i) {
    Descriptor xi;
    for (Eigen::Index k = 0; k < xi.size(); ++k) xi[k] = rng.Uniform01();
    REQUIRE(a.DecideOn(xi, nullptr) == Status::kOk);
    REQUIRE(a.Reward(i % 3 == 0 ? Reward::kBad : Reward::kGood) == Status::kOk);
  }
  std::size_t n = 0;
  REQUIRE(SaveModelImage(a, saved, sizeof saved, &n) == Status::kOk);
  std::memcpy(old, saved, n);
  // The learner's fields in the config section (config_fields.h, bytes from the config's
  // start): delta_max 65, step_growth 87, step_shrink 91, step_max 99.
  PatchConfigFloat(old, n, 65, 1.5707964F);
  PatchConfigFloat(old, n, 87, 1.5F);
  PatchConfigFloat(old, n, 91, 0.5F);
  PatchConfigFloat(old, n, 99, 4.0F);
  REQUIRE(std::memcmp(old, saved, n) != 0);
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(old, n, &read) == Status::kOk);
  CHECK(ConfigHash(read) == ConfigHash(c));  // the unused fields dropped
  REQUIRE(b.Init(read, 9) == Status::kOk);
  REQUIRE(LoadModelImage(b, old, n) == Status::kOk);
  std::size_t m = 0;
  REQUIRE(SaveModelImage(b, again, sizeof again, &m) == Status::kOk);
  REQUIRE(m == n);
  CHECK(std::memcmp(again, saved, n) == 0);  // the same model, saved as the seam saves it
}

}  // namespace
}  // namespace beckon
