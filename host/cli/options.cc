#include "options.h"

#include <cstdio>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "beckon/config_fields.h"

namespace beckon::cli {

LearnerConfig PresetLearner(const std::string& preset) {
  if (preset == kPresetPaper) return LearnerConfig{};
  if (preset != kPresetFewRewards) throw std::invalid_argument("unknown preset " + preset + " (paper, few-rewards)");
  return FewRewardsLearner();
}

void AddEngineOptions(CLI::App& app, EngineOptions& o, const std::string& preset) {
  namespace r = options;  // each option's name, help, bounds and values: beckon/options.h
  o.preset = preset;
  const char* g = "Learner (docs/algorithm.md §3-§4 and its extensions)";
  app.add_option("--preset", o.preset,
                 "learner preset: paper (the paper's learner) or few-rewards (monotone rule, spread of what was taught, "
                 "region search inside the world, retrain on a miss; with --search alternate: steps from 1 unit "
                 "x1.5 / x0.5 and a 90 deg heading search instead); the options below override it")
      ->check(CLI::IsMember({kPresetPaper, kPresetFewRewards}))->capture_default_str()->group(g);
  o.delta_option = AddNumber(app, r::kDeltaMaxDeg, o.delta_max_deg)->capture_default_str()->group(g);
  o.step_len_option = AddNumber(app, r::kStepLen, o.step_len)->capture_default_str()->group(g);
  o.strict_option = AddFlag(app, r::kStrictQ, o.strict_q)->group(g);
  o.retrain_option = AddFlag(app, r::kRetrainOnMiss, o.retrain_on_miss)->group(g);
  AddChoice(app, r::kRuleOption, o.rule)->group(g);
  AddChoice(app, r::kSpreadOption, o.spread)->group(g);
  AddChoice(app, r::kSearchOption, o.search)->group(g);
  // Unset (0) means the preset's value: no default to show.
  using Row = std::pair<const options::Number*, double*>;
  for (const Row& row : {Row{&r::kRegionSettle, &o.region_settle}, Row{&r::kRegionWiden, &o.region_widen},
                         Row{&r::kStepGrowth, &o.step_growth}, Row{&r::kStepShrink, &o.step_shrink},
                         Row{&r::kStepMin, &o.step_min}, Row{&r::kStepMax, &o.step_max}}) {
    AddNumber(app, *row.first, *row.second)->group(g);
  }
  app.add_option("--world", o.world, "clamp actions to the world: none, or turtlesim (11.09 x 11.09, spawn at the centre)")
      ->check(CLI::IsMember({"none", "turtlesim"}))->group(g);
  AddChoice(app, r::kInitHeadingOption, o.init_heading)->capture_default_str()->group(g);
  AddChoice(app, r::kMediumOption, o.medium)->capture_default_str()->group(g);
  const char* n = "GNG (docs/algorithm.md §2; defaults are the paper's)";
  for (const Row& row : {Row{&r::kEpsB, &o.eps_b}, Row{&r::kEpsN, &o.eps_n}}) {
    AddNumber(app, *row.first, *row.second)->capture_default_str()->group(n);
  }
  AddNumber(app, r::kLambda, o.lambda)->capture_default_str()->group(n);
  for (const Row& row : {Row{&r::kAlpha, &o.alpha}, Row{&r::kBeta, &o.beta}}) {
    AddNumber(app, *row.first, *row.second)->capture_default_str()->group(n);
  }
  AddNumber(app, r::kMaxAge, o.max_age)->capture_default_str()->group(n);
  AddChoice(app, r::kErrorDecayOption, o.error_decay)->capture_default_str()->group(n);
  AddChoice(app, r::kRemovalOption, o.removal)->capture_default_str()->group(n);
  AddChoice(app, r::kGrowthOption, o.growth)->capture_default_str()->group(n);
}

void AddDataOptions(CLI::App& app, DataOptions& o, const std::string& descriptor) {
  namespace r = options;
  const char* g = "Data (docs/algorithm.md §1, §9)";
  o.descriptor = descriptor;
  AddChoice(app, r::kDescriptorOption, o.descriptor)->capture_default_str()->group(g);
  app.add_option("--joint", o.joint, "joint to follow: a name such as HAND_LEFT, or active-hand (default: HAND_RIGHT for MSRC-12, active-hand otherwise)")->group(g);
  app.add_option("--format", o.format, "stream format, detected from the content by default")
      ->check(CLI::IsMember({"auto", "msrc12", "kinect2", "beckon-csv"}))->capture_default_str()->group(g);
  AddChoice(app, r::kScalingOption, o.scaling)->capture_default_str()->group(g);
  AddChoice(app, r::kEvolutionOption, o.evolution)->capture_default_str()->group(g);
  AddNumber(app, r::kEvolutionSteps, o.evolution_steps)->capture_default_str()->group(g);
  app.add_option("--ideal-scaling", o.ideal_scaling, "ranges of an ideal dataset: the source's (docs/algorithm.md §9) or source-and-copies")
      ->check(CLI::IsMember({"source", "source-and-copies"}))->capture_default_str()->group(g);
  AddChoice(app, r::kDescriptorFrameOption, o.descriptor_frame)->capture_default_str()->group(g);
  CLI::Option* gestures =
      app.add_option("--gestures", o.gestures_json,
                     "JSON file mapping recorded labels to the paper's three gestures: {\"gestures\": {\"G3\": \"go_away\"}}")
          ->check(CLI::ExistingFile)->group(g);
  app.add_option("--vocabulary", o.vocabulary_json,
                 "JSON file of the gestures themselves (up to " + std::to_string(kMaxGestures) +
                     "), replacing the paper's three and --gestures: {\"gestures\": [{\"key\": \"come_closer\", \"title\": "
                     "\"come closer\", \"labels\": [\"G11\"], \"goal\": {\"x\": 3.95, \"y\": 3.95, \"theta_deg\": 45}}, ...]} "
                     "(host/data/vocabularies/msrc12-seven.json: seven MSRC-12 gestures)")
      ->check(CLI::ExistingFile)->excludes(gestures)->group(g);
}

EngineConfig MakeEngineConfig(const EngineOptions& o) {
  EngineConfig c;
  c.learner = PresetLearner(o.preset);
  auto given = [](const CLI::Option* opt) { return opt == nullptr || opt->count() > 0; };
  if (!o.search.empty()) c.learner.search = ParseChoice(options::kSearch, o.search);
  // The few-rewards preset with a heading search walks as the preset did before its region
  // search: 90 degree turns, steps from 1 unit x1.5 / x0.5 within [0.05, 4].
  if (o.preset == kPresetFewRewards && c.learner.search != HeadingSearch::kRegion) c.learner = WithFewRewardsWalk(c.learner);
  if (given(o.delta_option)) c.learner.delta_max_rad = static_cast<float>(o.delta_max_deg * 3.14159265358979323846 / 180.0);
  if (given(o.step_len_option)) c.learner.step_len = static_cast<float>(o.step_len);
  if (given(o.strict_option)) c.learner.strict_q = o.strict_q;
  if (given(o.retrain_option)) c.learner.retrain_on_miss = o.retrain_on_miss;
  if (!o.rule.empty()) c.learner.rule = ParseChoice(options::kRule, o.rule);
  if (!o.spread.empty()) c.learner.spread = ParseChoice(options::kSpread, o.spread);
  if (o.region_settle > 0.0) c.learner.region_settle = static_cast<float>(o.region_settle);
  if (o.region_widen > 0.0) c.learner.region_widen = static_cast<float>(o.region_widen);
  if (o.step_growth > 0.0) c.learner.step_growth = static_cast<float>(o.step_growth);
  if (o.step_shrink > 0.0) c.learner.step_shrink = static_cast<float>(o.step_shrink);
  if (o.step_min > 0.0) c.learner.step_min = static_cast<float>(o.step_min);
  if (o.step_max > 0.0) c.learner.step_max = static_cast<float>(o.step_max);
  if (!o.world.empty()) c.learner.world_half_extent = o.world == "turtlesim" ? kTurtlesimHalfExtent : 0.0F;
  // A step length given alone stays valid: the bounds follow it unless given too.
  if (o.step_min <= 0.0 && c.learner.step_min > c.learner.step_len) c.learner.step_min = c.learner.step_len;
  if (o.step_max <= 0.0 && c.learner.step_max < c.learner.step_len) c.learner.step_max = c.learner.step_len;
  c.learner.init_heading = ParseChoice(options::kInitHeading, o.init_heading);
  c.learner.medium = ParseChoice(options::kMedium, o.medium);
  c.gng.eps_b = static_cast<float>(o.eps_b);
  c.gng.eps_n = static_cast<float>(o.eps_n);
  c.gng.lambda = static_cast<std::uint32_t>(o.lambda);
  c.gng.alpha = static_cast<float>(o.alpha);
  c.gng.beta = static_cast<float>(o.beta);
  c.gng.max_age = static_cast<std::uint8_t>(o.max_age);
  c.gng.decay = ParseChoice(options::kErrorDecay, o.error_decay);
  c.gng.removal = ParseChoice(options::kRemoval, o.removal);
  c.gng.growth = ParseChoice(options::kGrowth, o.growth);
  if (c.gng.Validate() != Status::kOk) throw std::invalid_argument("the GNG settings are out of range (see --help)");
  if (c.learner.search == HeadingSearch::kRegion && !(c.learner.world_half_extent > 0.0F)) {
    throw std::invalid_argument("--search region (the few-rewards preset's search) needs a world to search in: add --world turtlesim, or choose --search alternate");
  }
  if (c.learner.Validate() != Status::kOk && WithoutUnusedFields(c.learner).Validate() == Status::kOk) {
    throw std::invalid_argument(c.learner.search == HeadingSearch::kRegion
                                    ? "--search region has no heading and no steps to adapt, and does not use the "
                                      "neighbourhood's members: leave out --delta-max-deg, --step-growth, --step-shrink, "
                                      "--step-max, --strict-q and --medium, or choose --search random or alternate"
                                    : "--region-settle and --region-widen are the region search's: add --search region");
  }
  if (c.learner.Validate() != Status::kOk) {
    throw std::invalid_argument("the learner settings are out of range: --step-min <= --step-len <= --step-max (see --help)");
  }
  return c;
}

host::DatasetOptions MakeDatasetOptions(const DataOptions& o) {
  host::DatasetOptions d;
  if (!o.joint.empty()) d.joint = host::JointChoice::Parse(o.joint);
  d.format = *host::ParseStreamFormat(o.format);
  d.scaling = ParseChoice(options::kScaling, o.scaling);
  d.descriptor.evolution = ParseChoice(options::kEvolution, o.evolution);
  d.descriptor.evolution_steps = static_cast<std::uint8_t>(o.evolution_steps);
  d.descriptor.frame = ParseChoice(options::kDescriptorFrame, o.descriptor_frame);
  d.descriptor.kind = ParseChoice(options::kDescriptor, o.descriptor);
  d.ideal_scaling = o.ideal_scaling == "source-and-copies" ? host::IdealScaling::kSourceAndCopies : host::IdealScaling::kSource;
  if (!o.gestures_json.empty()) d.gestures = host::GestureMap::FromJsonFile(o.gestures_json);
  if (!o.vocabulary_json.empty()) d.gestures = host::GestureMap::FromVocabularyFile(o.vocabulary_json);
  return d;
}

host::Dataset LoadDataset(const std::string& spec, const host::DatasetOptions& options, std::uint64_t seed) {
  if (spec == "ideal") {
    host::Dataset takes = host::LoadRecorded(host::BundledLabanDir(), options);
    host::Dataset d = host::MakeIdeal(takes, options, seed);
    d.name = "ideal";
    d.skipped = takes.skipped;
    return d;
  }
  if (spec.rfind("ideal:", 0) == 0) {
    host::Dataset real = host::LoadRecorded(spec.substr(6), options);
    host::Dataset d = host::MakeIdeal(real, options, seed);
    d.name = spec;
    d.skipped = real.skipped;
    return d;
  }
  return host::LoadRecorded(spec, options);
}

void ReportSkipped(const host::Dataset& d, bool verbose) {
  if (d.skipped.empty()) return;
  std::fprintf(stderr, "%zu window(s) or file(s) skipped while building %s:\n", d.skipped.size(), d.name.c_str());
  const std::size_t shown = verbose ? d.skipped.size() : std::min<std::size_t>(d.skipped.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) std::fprintf(stderr, "  %s\n", d.skipped[i].c_str());
  if (shown < d.skipped.size()) std::fprintf(stderr, "  ... and %zu more (--verbose lists all)\n", d.skipped.size() - shown);
}

namespace {
template <class T>
double AsNumber(T value) {
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<std::underlying_type_t<T>>(value));
  } else {
    return static_cast<double>(value);
  }
}
}  // namespace

std::string ConfigDifference(const EngineConfig& model, const EngineConfig& options) {
  std::string out;
  auto field = [&out](const char* name, auto a, auto b) {
    if (AsNumber(a) == AsNumber(b)) return;
    char text[160];
    if constexpr (std::is_enum_v<decltype(a)>) {  // as the option spells it (beckon/options.h)
      std::snprintf(text, sizeof text, "%s%s %s (model) vs %s (options)", out.empty() ? "" : "; ", name,
                    beckon::options::Spell(a), beckon::options::Spell(b));
    } else {
      std::snprintf(text, sizeof text, "%s%s %.9g (model) vs %.9g (options)", out.empty() ? "" : "; ", name,
                    AsNumber(a), AsNumber(b));
    }
    out += text;
  };
#define BECKON_FIELD(path, last) field(#path, model.path, options.path);
  BECKON_CONFIG_FIELDS_V1(BECKON_FIELD)
  BECKON_CONFIG_FIELDS_V2(BECKON_FIELD)
  BECKON_CONFIG_FIELDS_V3(BECKON_FIELD)
  BECKON_CONFIG_FIELDS_V4(BECKON_FIELD)
  BECKON_CONFIG_FIELDS_V5(BECKON_FIELD)
  BECKON_CONFIG_FIELDS_V6(BECKON_FIELD)
#undef BECKON_FIELD
  return out;
}

}  // namespace beckon::cli
