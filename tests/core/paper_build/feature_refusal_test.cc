// A firmware build without any feature beyond the paper (beckon_core_variant with no FEATURES,
// like tools/size's paper image): every config and model image that needs a feature is
// refused with Status::kUnsupportedFeature, and nothing changes. Built against its own core
// library (tests/core/CMakeLists.txt: core_paper_build_tests).
#include <doctest/doctest.h>

#include <cstring>
#include <initializer_list>

#include "beckon/engine.h"
#include "beckon/features.h"
#include "beckon/model_image.h"
#include "beckon/spotter.h"

#include "../model_image_patch.h"

namespace beckon {
namespace {

static_assert(kCompiledFeatures == 0U, "this suite is built without any feature");
static_assert(BECKON_WITH_FOLLOW == 0, "nor the person spotter");
static_assert(BECKON_WITH_GROWTH == 0, "nor the growing GNG");

TEST_CASE("paper build: the paper's config is fine, every feature's config is unsupported") {
  CHECK(LearnerConfig{}.Validate() == Status::kOk);
  CHECK(EngineConfig{}.Validate() == Status::kOk);
  auto unsupported = [](LearnerConfig l) { return l.Validate() == Status::kUnsupportedFeature; };
  LearnerConfig l;
  l.rule = UpdateRule::kMonotone;
  CHECK(unsupported(l));
  l = LearnerConfig{};
  l.step_growth = 1.5F;
  CHECK(unsupported(l));
  l = LearnerConfig{};
  l.search = HeadingSearch::kAlternate;
  CHECK(unsupported(l));
  l = LearnerConfig{};
  l.search = HeadingSearch::kRegion;
  l.world_half_extent = kTurtlesimHalfExtent;
  CHECK(unsupported(l));
  for (Spread s : {Spread::kNeighbours, Spread::kComponent, Spread::kTaught, Spread::kNearest, Spread::kShared}) {
    l = LearnerConfig{};
    l.spread = s;
    CHECK(unsupported(l));
  }
  CHECK(unsupported(FewRewardsLearner()));
  // Units combined meaninglessly are invalid, whatever the build has.
  l = FewRewardsLearner();
  l.step_growth = 1.5F;
  CHECK(l.Validate() == Status::kInvalidConfig);
  EngineConfig e;
  e.descriptor.kind = DescriptorKind::kStatistics;
  CHECK(e.Validate() == Status::kUnsupportedFeature);
  e = EngineConfig{};
  e.descriptor.evolution = Evolution::kPeronaMalik;
  CHECK(e.Validate() == Status::kUnsupportedFeature);
  for (GngGrowth g : {GngGrowth::kProtect, GngGrowth::kGrow}) {
    e = EngineConfig{};
    e.gng.growth = g;
    CHECK(e.Validate() == Status::kUnsupportedFeature);
  }
  e = EngineConfig{};
  e.gng.growth = static_cast<GngGrowth>(7);  // out of range: invalid, whatever the build has
  CHECK(e.Validate() == Status::kInvalidConfig);
}

TEST_CASE("paper build: Engine::Init with a feature it lacks changes nothing") {
  static Engine<GngModel<4>> engine;
  EngineConfig c;
  REQUIRE(engine.Init(c, 1) == Status::kOk);
  const std::uint64_t state = engine.rng().state();
  EngineConfig monotone = c;
  monotone.learner.rule = UpdateRule::kMonotone;
  CHECK(engine.Init(monotone, 2) == Status::kUnsupportedFeature);
  CHECK(engine.config().learner.rule == UpdateRule::kPaper);
  CHECK(engine.rng().state() == state);
}

// Sets one config byte of an image and makes it consistent again (config hash, CRC): an image
// a build with the feature would have written.
void PatchConfigByte(std::uint8_t* image, std::size_t size, std::size_t config_offset, std::uint8_t v) {
  image[kModelImageHeaderBytes + config_offset] = v;
  test::ResealPatchedConfig(image, size);
}

TEST_CASE("paper build: an image that needs a feature is refused with kUnsupportedFeature, the engine unchanged") {
  static Engine<GngModel<8>> engine;
  static std::uint8_t image[ModelImageCapacity<GngModel<8>>()];
  static std::uint8_t before[ModelImageCapacity<GngModel<8>>()];
  static std::uint8_t after[ModelImageCapacity<GngModel<8>>()];
  REQUIRE(engine.Init(EngineConfig{}, 5) == Status::kOk);
  Rng rng(6);
  for (int i = 0; i < 100; ++i) {
    Descriptor xi;
    for (Eigen::Index k = 0; k < xi.size(); ++k) xi[k] = rng.Uniform01();
    REQUIRE(engine.Pretrain(xi) == Status::kOk);
  }
  std::size_t n = 0;
  REQUIRE(SaveModelImage(engine, image, sizeof image, &n) == Status::kOk);
  REQUIRE(SaveModelImage(engine, before, sizeof before, &n) == Status::kOk);
  REQUIRE(LoadModelImage(engine, image, n) == Status::kOk);  // its own image loads
  // Config bytes (config_fields.h, from the config's start): rule 84, spread 85, search 86,
  // descriptor kind 117.
  struct Case {
    std::size_t offset;
    std::uint8_t value;
  };
  for (const Case& k : {Case{84, 1}, Case{85, 1}, Case{85, 3}, Case{85, 4}, Case{86, 1}, Case{117, 1}}) {
    std::memcpy(image, before, n);
    PatchConfigByte(image, n, k.offset, k.value);
    EngineConfig read;
    CAPTURE(k.offset);
    CHECK(ReadModelImageConfig(image, n, &read) == Status::kUnsupportedFeature);
    CHECK(LoadModelImage(engine, image, n) == Status::kUnsupportedFeature);
    std::size_t m = 0;
    REQUIRE(SaveModelImage(engine, after, sizeof after, &m) == Status::kOk);
    CHECK(std::memcmp(after, before, n) == 0);
  }
  // The paper's state only: the unit fields of a slot are written as their neutral values.
  std::memcpy(image, before, n);
  CHECK(LoadModelImage(engine, image, n) == Status::kOk);
}

TEST_CASE("paper build: the person spotter is not compiled in, its config is refused, issue 10's spotter works") {
  SpotterConfig c;
  Spotter s;
  CHECK(s.Init(c) == Status::kOk);
  c.mode = SpotMode::kFollow;
  CHECK(s.Init(c) == Status::kInvalidConfig);
  CHECK(s.config().mode == SpotMode::kExtension);  // the refused config changed nothing
}

}  // namespace
}  // namespace beckon
