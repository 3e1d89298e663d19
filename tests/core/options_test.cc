// The option registry (beckon/options.h): each enum option's table spells every value once and
// parses each spelling back to its value; the Validates hold the bounds the registry gives the
// CLI, and the model image's enum checks end at the table's last value.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "beckon/actions.h"
#include "beckon/descriptor.h"
#include "beckon/gng.h"
#include "beckon/options.h"
#include "beckon/spotter.h"

using namespace beckon;

namespace {

// Every spelling parses back to its value, and every value prints as its spelling.
template <class E, std::size_t kN>
void CheckRoundTrip(const options::Spelling<E> (&table)[kN]) {
  for (const options::Spelling<E>& s : table) {
    CAPTURE(s.text);
    E parsed{};
    CHECK(options::Parse(table, s.text, &parsed));
    CHECK(parsed == s.value);
    CHECK(std::strcmp(options::Spell(table, s.value), s.text) == 0);
    CHECK(std::strcmp(options::Spell(s.value), s.text) == 0);  // the table of its type
    for (const options::Spelling<E>& other : table) {
      if (&other != &s) CHECK(std::strcmp(other.text, s.text) != 0);
    }
  }
}

}  // namespace

TEST_CASE("options: every enum value's spelling parses back to itself") {
  std::size_t tables = 0;
  options::ForEachTable([&](const auto& table) {
    CheckRoundTrip(table);
    ++tables;
  });
  CHECK(tables == 15);
}

TEST_CASE("options: Parse refuses what no table spells, and leaves the value alone") {
  Spread s = Spread::kTaught;
  for (const char* text : {"", "nearest ", "neares", "nearestx", "Nearest", "none\n"}) {
    CAPTURE(text);
    CHECK_FALSE(options::Parse(options::kSpread, text, &s));
    CHECK(s == Spread::kTaught);
  }
  CHECK(std::strcmp(options::Spell(options::kSpread, static_cast<Spread>(200)), "?") == 0);
}

TEST_CASE("options: the core's names are the tables'") {
  for (const auto& s : options::kSpread) CHECK(std::strcmp(SpreadName(s.value), s.text) == 0);
  for (const auto& s : options::kSearch) CHECK(std::strcmp(HeadingSearchName(s.value), s.text) == 0);
  for (const auto& s : options::kMedium) CHECK(std::strcmp(MediumRuleName(s.value), s.text) == 0);
}

TEST_CASE("options: an enum field past its table's last value is refused by Validate") {
  LearnerConfig l;
  REQUIRE(l.Validate() == Status::kOk);
  l.spread = static_cast<Spread>(static_cast<unsigned>(options::kLastOf<options::kSpread>) + 1U);
  CHECK(l.Validate() == Status::kInvalidConfig);
  l = LearnerConfig{};
  l.medium = static_cast<MediumRule>(static_cast<unsigned>(options::kLastOf<options::kMedium>) + 1U);
  CHECK(l.Validate() == Status::kInvalidConfig);
  GngConfig g;
  g.removal = static_cast<IsolatedRemoval>(static_cast<unsigned>(options::kLastOf<options::kRemoval>) + 1U);
  CHECK(g.Validate() == Status::kInvalidConfig);
  g = GngConfig{};
  g.growth = static_cast<GngGrowth>(static_cast<unsigned>(options::kLastOf<options::kGrowth>) + 1U);
  CHECK(g.Validate() == Status::kInvalidConfig);
  DescriptorConfig d;
  d.kind = static_cast<DescriptorKind>(static_cast<unsigned>(options::kLastOf<options::kDescriptor>) + 1U);
  CHECK(d.Validate() == Status::kInvalidConfig);
  SpotterConfig sc;
  sc.centre = static_cast<SpotCentre>(static_cast<unsigned>(options::kLastOf<options::kCentre>) + 1U);
  CHECK(sc.Validate() == Status::kInvalidConfig);
}

TEST_CASE("options: the Validates accept the registry's bounds and refuse just past them") {
  // A heading search with steps: step_growth and step_shrink are its fields.
  auto learner = [](float LearnerConfig::*field, float v) {
    LearnerConfig l;
    l.*field = v;
    return l.Validate();
  };
  struct Row {
    float LearnerConfig::*field;
    const options::Bounds& bounds;
  };
  for (const Row& r : {Row{&LearnerConfig::step_growth, options::kStepGrowthBounds},
                       Row{&LearnerConfig::step_shrink, options::kStepShrinkBounds}}) {
    CAPTURE(r.bounds.lo);
    CHECK(learner(r.field, options::Float(r.bounds.lo)) == Status::kOk);
    CHECK(learner(r.field, options::Float(r.bounds.hi)) == Status::kOk);
    CHECK(learner(r.field, std::nextafter(static_cast<float>(r.bounds.lo), -1.0F)) == Status::kInvalidConfig);
    CHECK(learner(r.field, std::nextafter(static_cast<float>(r.bounds.hi), 100.0F)) == Status::kInvalidConfig);
  }
  // The region search's own settings.
  LearnerConfig region = FewRewardsLearner();
  REQUIRE(region.Validate() == Status::kOk);
  for (const Row& r : {Row{&LearnerConfig::region_settle, options::kRegionSettleBounds},
                       Row{&LearnerConfig::region_widen, options::kRegionWidenBounds}}) {
    CAPTURE(r.bounds.lo);
    LearnerConfig l = region;
    l.*r.field = static_cast<float>(r.bounds.lo);
    CHECK(l.Validate() == Status::kOk);
    l.*r.field = static_cast<float>(r.bounds.hi);
    CHECK(l.Validate() == Status::kOk);
    l.*r.field = std::nextafter(static_cast<float>(r.bounds.lo), -1.0F);
    CHECK(l.Validate() == Status::kInvalidConfig);
    l.*r.field = std::nextafter(static_cast<float>(r.bounds.hi), 100.0F);
    CHECK(l.Validate() == Status::kInvalidConfig);
  }
  GngConfig g;
  g.max_age = static_cast<std::uint8_t>(options::kMaxAgeBounds.hi);
  CHECK(g.Validate() == Status::kOk);
  g.max_age = static_cast<std::uint8_t>(options::kMaxAgeBounds.hi + 1.0);
  CHECK(g.Validate() == Status::kInvalidConfig);
  g.max_age = static_cast<std::uint8_t>(options::kMaxAgeBounds.lo - 1.0);
  CHECK(g.Validate() == Status::kInvalidConfig);
  DescriptorConfig d;
  d.evolution_steps = static_cast<std::uint8_t>(options::kEvolutionStepsBounds.hi);
  CHECK(d.Validate() == Status::kOk);
  d.evolution_steps = static_cast<std::uint8_t>(options::kEvolutionStepsBounds.hi + 1.0);
  CHECK(d.Validate() == Status::kInvalidConfig);
  SpotterConfig s;
  s.smooth_frames = static_cast<std::uint16_t>(options::kSmoothBounds.hi);
  CHECK(s.Validate() == Status::kOk);
  s.smooth_frames = static_cast<std::uint16_t>(options::kSmoothBounds.hi + 1.0);
  CHECK(s.Validate() == Status::kInvalidConfig);
  s.smooth_frames = static_cast<std::uint16_t>(options::kSmoothBounds.lo - 1.0);
  CHECK(s.Validate() == Status::kInvalidConfig);
}

TEST_CASE("options: a number option's default is its config's") {
  CHECK(options::kStepLen.fallback == static_cast<double>(LearnerConfig{}.step_len));
  CHECK(options::kEpsB.fallback == static_cast<double>(GngConfig{}.eps_b));
  CHECK(options::kLambda.fallback == static_cast<double>(GngConfig{}.lambda));
  CHECK(options::kMaxAge.fallback == static_cast<double>(GngConfig{}.max_age));
  CHECK(options::kEvolutionSteps.fallback == static_cast<double>(DescriptorConfig{}.evolution_steps));
  CHECK(options::kOpen.fallback == static_cast<double>(SpotterConfig{}.open_ratio));
  CHECK(static_cast<float>(options::kDeltaMaxDeg.fallback * 3.14159265358979323846 / 180.0) ==
        LearnerConfig{}.delta_max_rad);
}
