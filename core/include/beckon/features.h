#pragma once
// The features beyond the paper, as a set: which ones a build compiled in (config.h's
// BECKON_WITH_* switches) and which ones a config needs. A config is the name of its features:
// its fields say which units it uses (a model image carries its config, so an image names its
// features the same way; docs/model-image.md). Engine::Init, LearnerConfig::Validate and the
// model image refuse a config that needs a feature this build lacks with
// Status::kUnsupportedFeature, before anything changes.

#include <cstdint>

#include "beckon/config.h"

namespace beckon {

/// One bit per feature (FeatureSet).
enum class Feature : std::uint16_t {
  kStatistics = 1U << 0,  ///< DescriptorKind::kStatistics (statistics.h)
  kMonotone = 1U << 1,    ///< UpdateRule::kMonotone
  kSteps = 1U << 2,       ///< step adaptation: step_growth or step_shrink != 1
  kAlternate = 1U << 3,   ///< HeadingSearch::kAlternate
  kRegion = 1U << 4,      ///< HeadingSearch::kRegion
  kShown = 1U << 5,       ///< the region search's refused-end base: region search with a spread
  kWalk = 1U << 6,        ///< the walk a cluster follows: any spread
  kAdopt = 1U << 7,       ///< Spread::kNeighbours, kComponent
  kTaught = 1U << 8,      ///< Spread::kTaught (and kNearest)
  kNearest = 1U << 9,     ///< Spread::kNearest
  kPeronaMalik = 1U << 10,  ///< Evolution::kPeronaMalik (the descriptor's other reading of algorithm.md §1)
  kShare = 1U << 11,        ///< Spread::kShared (learner/share.cc)
};
inline constexpr unsigned kFeatureCount = 12;

/// A set of features, one bit each.
using FeatureSet = std::uint16_t;
constexpr FeatureSet Bit(Feature f) { return static_cast<FeatureSet>(f); }

/// The features this build compiled in.
inline constexpr FeatureSet kCompiledFeatures = static_cast<FeatureSet>(
    (BECKON_WITH_STATISTICS ? Bit(Feature::kStatistics) : 0U) | (BECKON_WITH_MONOTONE ? Bit(Feature::kMonotone) : 0U) |
    (BECKON_WITH_STEPS ? Bit(Feature::kSteps) : 0U) | (BECKON_WITH_ALTERNATE ? Bit(Feature::kAlternate) : 0U) |
    (BECKON_WITH_REGION ? Bit(Feature::kRegion) : 0U) | (BECKON_WITH_SHOWN ? Bit(Feature::kShown) : 0U) |
    (BECKON_WITH_WALK ? Bit(Feature::kWalk) : 0U) | (BECKON_WITH_ADOPT ? Bit(Feature::kAdopt) : 0U) |
    (BECKON_WITH_TAUGHT ? Bit(Feature::kTaught) : 0U) | (BECKON_WITH_NEAREST ? Bit(Feature::kNearest) : 0U) |
    (BECKON_WITH_PERONA_MALIK ? Bit(Feature::kPeronaMalik) : 0U) | (BECKON_WITH_SHARE ? Bit(Feature::kShare) : 0U));

/// "statistics", "monotone", "steps", "alternate", "region", "shown", "walk", "adopt",
/// "taught", "nearest", "perona-malik", "share" (the CMake option of each is BECKON_WITH_ and the name
/// in capitals, '-' as '_').
const char* FeatureName(Feature f);

/// Feature i of kFeatureCount, in bit order.
constexpr Feature FeatureAt(unsigned i) { return static_cast<Feature>(1U << i); }

}  // namespace beckon
