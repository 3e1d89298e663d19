#pragma once
// The option registry: every tunable of the engine a user can set, in one place. For each enum
// option the spelling of each value (one table, read by the parsing side and the printing side
// alike: the CLI's choices, summary.json, a model's settings in words, the page's state); for
// each number option its bounds and its default; for each option one line of help.
//
// The defaults stay in the config structs (gng.h, actions.h, descriptor.h, spotter.h): the
// rows read them. The bounds a Validate shares with the CLI are read by that Validate. Only
// host code reads the help (the firmware references none of it, so the linker keeps none of
// its strings); the spelling tables reach a firmware image only if it prints a name.
// Constexpr tables, no heap, no I/O.

#include <cstddef>
#include <type_traits>

#include "beckon/actions.h"
#include "beckon/config.h"
#include "beckon/descriptor.h"
#include "beckon/gng.h"
#include "beckon/spotter.h"

#define BECKON_OPTIONS_STR2(x) #x
#define BECKON_OPTIONS_STR(x) BECKON_OPTIONS_STR2(x)

namespace beckon::options {

// --- values: the spelling of each enumerator ------------------------------------------------

/// One value of an enum option as the CLI, the JSON and the page spell it.
template <class E>
struct Spelling {
  E value;
  const char* text;
};

// In the order the CLI lists them.
inline constexpr Spelling<Radius> kRadius[] = {{Radius::kSmall, "small"}, {Radius::kMedium, "medium"}, {Radius::kLarge, "large"}};
inline constexpr Spelling<MediumRule> kMedium[] = {
    {MediumRule::kLinkedMean, "linked-mean"}, {MediumRule::kEdgeMean, "edge-mean"}, {MediumRule::kAllWithin, "all-within"}};
inline constexpr Spelling<InitHeading> kInitHeading[] = {{InitHeading::kZero, "zero"}, {InitHeading::kRandom, "random"}};
inline constexpr Spelling<UpdateRule> kRule[] = {{UpdateRule::kPaper, "paper"}, {UpdateRule::kMonotone, "monotone"}};
inline constexpr Spelling<Spread> kSpread[] = {{Spread::kNone, "none"},
                                               {Spread::kNeighbours, "neighbours"},
                                               {Spread::kComponent, "component"},
                                               {Spread::kTaught, "taught"},
                                               {Spread::kNearest, "nearest"},
                                               {Spread::kShared, "shared"}};
inline constexpr Spelling<HeadingSearch> kSearch[] = {
    {HeadingSearch::kRandom, "random"}, {HeadingSearch::kAlternate, "alternate"}, {HeadingSearch::kRegion, "region"}};
inline constexpr Spelling<ErrorDecay> kErrorDecay[] = {{ErrorDecay::kEveryStep, "every-step"},
                                                       {ErrorDecay::kInsertionSteps, "insertion"}};
inline constexpr Spelling<IsolatedRemoval> kRemoval[] = {{IsolatedRemoval::kAll, "all"},
                                                         {IsolatedRemoval::kOnePerStep, "one-per-step"}};
inline constexpr Spelling<GngGrowth> kGrowth[] = {
    {GngGrowth::kNone, "none"}, {GngGrowth::kProtect, "protect"}, {GngGrowth::kGrow, "grow"}};
inline constexpr Spelling<Evolution> kEvolution[] = {{Evolution::kLinear, "linear"}, {Evolution::kPeronaMalik, "pm"}};
inline constexpr Spelling<Scaling> kScaling[] = {{Scaling::kPooled, "pooled"}, {Scaling::kPerAxis, "per-axis"}};
inline constexpr Spelling<DescriptorFrame> kDescriptorFrame[] = {{DescriptorFrame::kSensor, "sensor"},
                                                                 {DescriptorFrame::kBody, "body"}};
inline constexpr Spelling<DescriptorKind> kDescriptor[] = {{DescriptorKind::kDynamicInstants, "instants"},
                                                           {DescriptorKind::kStatistics, "statistics"}};
inline constexpr Spelling<SpotMode> kSpotter[] = {{SpotMode::kFollow, "follow"}, {SpotMode::kExtension, "extension"}};
inline constexpr Spelling<SpotCentre> kCentre[] = {{SpotCentre::kPeak, "peak"}, {SpotCentre::kMidpoint, "midpoint"}};

/// Calls f(table) for each table above: code generic over the config's fields (the CLI's
/// ConfigDifference) and the tests.
template <class F>
constexpr void ForEachTable(F&& f) {
  f(kRadius); f(kMedium); f(kInitHeading); f(kRule); f(kSpread); f(kSearch); f(kErrorDecay); f(kRemoval);
  f(kGrowth); f(kEvolution); f(kScaling); f(kDescriptorFrame); f(kDescriptor); f(kSpotter); f(kCentre);
}

/// The spelling of v in table t; "?" for a value the table lacks.
template <class E, std::size_t kN>
constexpr const char* Spell(const Spelling<E> (&t)[kN], E v) {
  for (std::size_t i = 0; i < kN; ++i) {
    if (t[i].value == v) return t[i].text;
  }
  return "?";
}

constexpr bool SameText(const char* a, const char* b) {
  std::size_t i = 0;
  while (a[i] != '\0' && a[i] == b[i]) ++i;  // bounded by the table's (literal) spelling
  return a[i] == b[i];
}

/// The spelling of v in the table of its type (ForEachTable); "?" for an enum without one.
template <class E>
constexpr const char* Spell(E v) {
  const char* text = "?";
  ForEachTable([&](const auto& table) {
    if constexpr (std::is_same_v<std::decay_t<decltype(table[0].value)>, E>) text = Spell(table, v);
  });
  return text;
}

/// The value table t spells `text`: true and *out set, or false and *out unchanged.
template <class E, std::size_t kN>
constexpr bool Parse(const Spelling<E> (&t)[kN], const char* text, E* out) {
  for (std::size_t i = 0; i < kN; ++i) {
    if (SameText(t[i].text, text)) {
      *out = t[i].value;
      return true;
    }
  }
  return false;
}

/// The largest enumerator the table spells: the last valid value of a config field (Validate,
/// and the model image's check of an enum byte: config_fields.h).
template <class E, std::size_t kN>
constexpr E Last(const Spelling<E> (&t)[kN]) {
  E last = t[0].value;
  for (std::size_t i = 1; i < kN; ++i) {
    if (static_cast<unsigned>(t[i].value) > static_cast<unsigned>(last)) last = t[i].value;
  }
  return last;
}

/// Last(t) as a constant, so that no code reads a table at run time for it.
template <const auto& kTable>
inline constexpr auto kLastOf = Last(kTable);

// Every table names each enumerator from 0 to its last once (so Last is the enum's last).
template <class E, std::size_t kN>
constexpr bool Dense(const Spelling<E> (&t)[kN]) {
  for (std::size_t v = 0; v < kN; ++v) {
    std::size_t seen = 0;
    for (std::size_t i = 0; i < kN; ++i) seen += static_cast<std::size_t>(t[i].value) == v ? 1U : 0U;
    if (seen != 1U) return false;
  }
  return true;
}
static_assert(Dense(kRadius) && Dense(kMedium) && Dense(kInitHeading) && Dense(kRule) && Dense(kSpread) &&
                  Dense(kSearch) && Dense(kErrorDecay) && Dense(kRemoval) && Dense(kGrowth) && Dense(kEvolution) && Dense(kScaling) &&
                  Dense(kDescriptorFrame) && Dense(kDescriptor) && Dense(kSpotter) && Dense(kCentre),
              "every enum option's table spells each of its values once");
static_assert(kRadiusCount == sizeof kRadius / sizeof kRadius[0], "a radius for each of knn_k's entries");

// --- bounds: closed ranges, as the CLI checks them; the Validate of the same field reads them

struct Bounds {
  double lo;
  double hi;
};

/// A bound as a float field compares with it (the config's fields are float).
constexpr float Float(double bound) { return static_cast<float>(bound); }

inline constexpr Bounds kDeltaMaxDegBounds{0.0, 180.0};
inline constexpr Bounds kStepLenBounds{0.001, 10.0};
inline constexpr Bounds kStepBounds{0.001, 10.0};  ///< --step-min, --step-max
inline constexpr Bounds kStepGrowthBounds{1.0, 4.0};
inline constexpr Bounds kStepShrinkBounds{0.05, 1.0};
inline constexpr Bounds kRegionSettleBounds{0.01, 10.0};
inline constexpr Bounds kRegionWidenBounds{1.0, 64.0};
inline constexpr Bounds kLambdaBounds{1.0, 1000000.0};
inline constexpr Bounds kMaxAgeBounds{1.0, 253.0};
inline constexpr Bounds kEvolutionStepsBounds{0.0, 64.0};
inline constexpr Bounds kLeadFramesBounds{0.0, static_cast<double>(kWindowFrames)};
inline constexpr Bounds kRatioBounds{0.01, 10.0};  ///< --open, --close
inline constexpr Bounds kSmoothBounds{1.0, static_cast<double>(kSpotMaxSmooth)};
inline constexpr Bounds kSegmentFramesBounds{8.0, static_cast<double>(kWindowFrames)};  ///< --min-frames, --max-frames
inline constexpr Bounds kEndFramesBounds{1.0, static_cast<double>(kWindowFrames)};  ///< --hold-frames, --still-frames
inline constexpr Bounds kSettleFramesBounds{0.0, static_cast<double>(kWindowFrames)};
inline constexpr Bounds kStillSpeedBounds{0.01, 100.0};
inline constexpr Bounds kEndShareBounds{0.01, 1.0};
inline constexpr Bounds kSplitShareBounds{0.0, 1.0};

/// --delta-max-deg's default in degrees: LearnerConfig's, kDefaultDeltaMaxRad.
inline constexpr double kDefaultDeltaMaxDeg = 40.0;
static_assert(static_cast<float>(kDefaultDeltaMaxDeg * 3.14159265358979323846 / 180.0) == kDefaultDeltaMaxRad,
              "--delta-max-deg's default is LearnerConfig's delta_max_rad in degrees");

// --- the options: name, values or bounds, default, one line of help (host code reads these) -

/// An enum option: its values are a Spelling table; its default is the config's (or the
/// command's: --spotter, --descriptor).
template <class E, std::size_t kN>
struct Choice {
  const char* name;
  const Spelling<E> (&values)[kN];
  const char* help;
};
template <class E, std::size_t kN>
constexpr Choice<E, kN> MakeChoice(const char* name, const Spelling<E> (&values)[kN], const char* help) {
  return {name, values, help};
}

/// A number option: its bounds (nullptr: the CLI checks none, Validate does), its default.
struct Number {
  const char* name;
  const Bounds* bounds;
  double fallback;  ///< the default the CLI shows; 0: unset, the preset's value
  const char* help;
};

/// An on/off option.
struct Flag {
  const char* name;
  const char* help;
};

// The learner (docs/algorithm.md §3-§4 and its extensions).
inline constexpr Number kDeltaMaxDeg{"--delta-max-deg", &kDeltaMaxDegBounds, kDefaultDeltaMaxDeg,
                                     "half-width of the angular correction, degrees (INTERPRETED)"};
inline constexpr Number kStepLen{"--step-len", &kStepLenBounds, static_cast<double>(LearnerConfig{}.step_len),
                                 "a fresh node's step length, turtlesim units (paper: 0.1; few-rewards: 1)"};
inline constexpr Flag kStrictQ{"--strict-q", "a positive candidate must also have Q >= the reference's Q"};
inline constexpr Flag kRetrainOnMiss{"--retrain-on-miss,!--no-retrain-on-miss", "a trained node that misses resumes learning"};
inline constexpr auto kRuleOption = MakeChoice(
    "--rule", kRule,
    "reward rule: paper (docs/algorithm.md §3) or monotone (judged against the node's own pose; a rejected attempt is never stored)");
inline constexpr auto kSpreadOption = MakeChoice(
    "--spread", kSpread,
    "what a node tries before it walks: none (the paper), neighbours or component (a trained node's action "
    "from its GNG cluster, once), taught (every taught action, nearest first, once per world cell), nearest "
    "(taught's adoption, and a decision continues the newest search among the " BECKON_OPTIONS_STR(BECKON_FOLLOW_NEAREST)
    " nodes nearest to the performance rather than among the GNG neighbours: under --descriptor statistics a "
    "gesture's nodes search as one), shared (nearest's walk with taught's adoption, and a refused adoption is "
    "refused for the untrained among those " BECKON_OPTIONS_STR(BECKON_FOLLOW_NEAREST) " nodes that lie nearer to "
    "the performance than to the refusing node)");
inline constexpr auto kSearchOption = MakeChoice(
    "--search", kSearch,
    "how a node searches for its action: after a bad answer turn the heading by random "
    "(theta + U(-d, d)) or alternate (+d, -d, +2d, -2d, ...); or region: every answer cuts the box of the world "
    "the goal can lie in, and the next action halves it (needs --world turtlesim)");
inline constexpr Number kRegionSettle{"--region-settle", &kRegionSettleBounds, 0.0,
                                      "region search: a box no longer than this on either side is settled and "
                                      "its centre tried, turtlesim units"};
inline constexpr Number kRegionWiden{"--region-widen", &kRegionWidenBounds, 0.0,
                                     "region search: a settled box whose centre is not done grows to this many "
                                     "times --region-settle around it (undoes a wrong answer)"};
inline constexpr Number kStepGrowth{"--step-growth", &kStepGrowthBounds, 0.0, "step factor after a good answer (1: fixed steps)"};
inline constexpr Number kStepShrink{"--step-shrink", &kStepShrinkBounds, 0.0, "step factor after a bad answer (1: fixed steps)"};
inline constexpr Number kStepMin{"--step-min", &kStepBounds, 0.0, "smallest adapted step, turtlesim units"};
inline constexpr Number kStepMax{"--step-max", &kStepBounds, 0.0, "largest adapted step, turtlesim units"};
inline constexpr auto kInitHeadingOption = MakeChoice("--init-heading", kInitHeading, "heading of a fresh node's first step");
inline constexpr auto kMediumOption = MakeChoice(
    "--medium", kMedium,
    "the GNG's medium radius (docs/algorithm.md §4): linked neighbours within their mean distance (linked-mean), "
    "within the network's mean edge length (edge-mean), or every node within that mean, linked or not (all-within)");
inline constexpr auto kRadiusOption = MakeChoice("--radius", kRadius, "neighbourhood");

// The GNG (docs/algorithm.md §2; defaults are the paper's). Validate checks the rates' ranges.
inline constexpr Number kEpsB{"--eps-b", nullptr, static_cast<double>(GngConfig{}.eps_b), "winner learning rate"};
inline constexpr Number kEpsN{"--eps-n", nullptr, static_cast<double>(GngConfig{}.eps_n), "neighbour learning rate"};
inline constexpr Number kLambda{"--lambda", &kLambdaBounds, GngConfig{}.lambda, "insert a node every lambda inputs"};
inline constexpr Number kAlpha{"--alpha", nullptr, static_cast<double>(GngConfig{}.alpha), "error decrease of q and f on insertion"};
inline constexpr Number kBeta{"--beta", nullptr, static_cast<double>(GngConfig{}.beta), "error decay per step"};
inline constexpr Number kMaxAge{"--max-age", &kMaxAgeBounds, GngConfig{}.max_age, "edges older than this are removed"};
inline constexpr auto kErrorDecayOption =
    MakeChoice("--error-decay", kErrorDecay, "every-step (Fritzke, DemoGNG) or insertion (the paper's listing)");
inline constexpr auto kRemovalOption = MakeChoice(
    "--removal", kRemoval, "isolated nodes: one-per-step (DemoGNG's order) or all at once (Fritzke, Algorithm 1 line 12)");
inline constexpr auto kGrowthOption = MakeChoice(
    "--growth", kGrowth,
    "the GNG while a person teaches (beyond the paper): none (the paper's step per reward), protect (taught nodes "
    "are never moved nor removed) or grow (protect, and a performance far from every node gets a node of its own)");

// The descriptor (docs/algorithm.md §1).
inline constexpr auto kDescriptorOption = MakeChoice(
    "--descriptor", kDescriptor,
    "what a window is described by: instants (the paper: five dynamic instants of one joint) or statistics "
    "(beyond the paper: where both hands are, how far and how fast they move, relative to the body; "
    "needs both hands, both shoulders and the shoulder and hip centres; kept by a model; docs/results.md "
    "measures both)");
inline constexpr auto kScalingOption =
    MakeChoice("--scaling", kScaling, "coordinate scaling ranges: one pooled range or one per axis");
inline constexpr auto kEvolutionOption =
    MakeChoice("--evolution", kEvolution, "the 'evolution time': repeated Gaussian passes or Perona-Malik");
inline constexpr Number kEvolutionSteps{"--evolution-steps", &kEvolutionStepsBounds, DescriptorConfig{}.evolution_steps,
                                        "evolution steps after the first smoothing pass"};
inline constexpr auto kDescriptorFrameOption = MakeChoice(
    "--descriptor-frame", kDescriptorFrame,
    "describe the hand in sensor space (the paper) or body-relative: from the hip centre, in torso lengths, "
    "so that a person standing elsewhere or of another size describes a gesture alike (needs HIP_CENTER and "
    "SHOULDER_CENTER; kept by a model; docs/results.md measures it)");

// The spotter (docs/algorithm.md, "Extension: spotting gestures in a stream").
inline constexpr auto kSpotterOption = MakeChoice(
    "--spotter", kSpotter,
    "follow: either hand against the person's own rest pose and range, decided when the movement ends "
    "(the segment is described); extension: one hand's extension against --open / --close, the window "
    "centred on the peak, decided when that window is complete (issue 10's)");
#if BECKON_WITH_FOLLOW
inline constexpr Number kLeadFrames{"--lead-frames", &kLeadFramesBounds, SpotterConfig{}.lead_frames,
                                    "follow: frames before a movement's start that its description includes"};
inline constexpr Number kHoldFrames{"--hold-frames", &kEndFramesBounds, SpotterConfig{}.hold_frames,
                                    "follow: a movement held still this many frames at its peak has ended"};
inline constexpr Number kStillFrames{"--still-frames", &kEndFramesBounds, SpotterConfig{}.still_frames,
                                     "follow: ... or still this many frames after a fall from its peak"};
inline constexpr Number kStillSpeed{"--still-speed", &kStillSpeedBounds, static_cast<double>(SpotterConfig{}.still_speed),
                                    "follow: a hand is still below this speed (torso lengths per second)"};
inline constexpr Number kEndShare{"--end-share", &kEndShareBounds, static_cast<double>(SpotterConfig{}.end_share),
                                  "follow: ... or once it fell back this share of its rise"};
inline constexpr Number kSplitShare{"--split-share", &kSplitShareBounds, static_cast<double>(SpotterConfig{}.split_share),
                                    "follow: back-to-back repetitions: a fall of this share of the rise and a rise as "
                                    "large again split the movement there (0: never)"};
inline constexpr Number kSettleFrames{"--settle-frames", &kSettleFramesBounds, SpotterConfig{}.settle_frames,
                                      "follow: a movement that ended by falling back is decided this many frames "
                                      "later (0: at once)"};
#endif
inline constexpr Number kOpen{"--open", &kRatioBounds, static_cast<double>(SpotterConfig{}.open_ratio),
                              "extension: a movement starts when the hand is this many torso lengths from the hip centre"};
inline constexpr Number kClose{"--close", &kRatioBounds, static_cast<double>(SpotterConfig{}.close_ratio),
                               "... and ends below this many (hysteresis; <= --open)"};
inline constexpr Number kSmooth{"--smooth", &kSmoothBounds, SpotterConfig{}.smooth_frames, "frames the extension is averaged over"};
inline constexpr Number kMinFrames{"--min-frames", &kSegmentFramesBounds, SpotterConfig{}.min_frames,
                                   "movements shorter than this are ignored"};
inline constexpr Number kMaxFrames{"--max-frames", &kSegmentFramesBounds, SpotterConfig{}.max_frames,
                                   "movements longer than this are split"};
inline constexpr auto kCentreOption = MakeChoice("--centre", kCentre, "window centre: the movement's peak or its midpoint");

}  // namespace beckon::options
