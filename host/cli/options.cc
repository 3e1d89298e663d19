#include "options.h"

#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include "beckon/config_fields.h"

namespace beckon::cli {

LearnerConfig PresetLearner(const std::string& preset) {
  if (preset == kPresetPaper) return LearnerConfig{};
  if (preset != kPresetFewRewards) throw std::invalid_argument("unknown preset " + preset + " (paper, few-rewards)");
  return FewRewardsLearner();
}

const char* RuleName(UpdateRule r) { return r == UpdateRule::kMonotone ? "monotone" : "paper"; }
// The names an enum option takes: each enumerator of `all`, as `name` spells it.
template <class E, std::size_t kN>
std::vector<std::string> Names(const E (&all)[kN], const char* (*name)(E)) {
  std::vector<std::string> names;
  for (E e : all) names.emplace_back(name(e));
  return names;
}

void AddEngineOptions(CLI::App& app, EngineOptions& o, const std::string& preset) {
  o.preset = preset;
  const char* g = "Learner (docs/algorithm.md §3-§4 and its extensions)";
  app.add_option("--preset", o.preset,
                 "learner preset: paper (the paper's learner) or few-rewards (monotone rule, spread of what was taught, "
                 "region search inside the world, retrain on a miss; with --search alternate: steps from 1 unit "
                 "x1.5 / x0.5 and a 90 deg heading search instead); the options below override it")
      ->check(CLI::IsMember({kPresetPaper, kPresetFewRewards}))->capture_default_str()->group(g);
  o.delta_option = app.add_option("--delta-max-deg", o.delta_max_deg, "half-width of the angular correction, degrees (INTERPRETED)")
      ->check(CLI::Range(0.0, 180.0))->capture_default_str()->group(g);
  o.step_len_option = app.add_option("--step-len", o.step_len, "a fresh node's step length, turtlesim units (paper: 0.1; few-rewards: 1)")
      ->check(CLI::Range(0.001, 10.0))->capture_default_str()->group(g);
  o.strict_option = app.add_flag("--strict-q", o.strict_q, "a positive candidate must also have Q >= the reference's Q")->group(g);
  o.retrain_option = app.add_flag("--retrain-on-miss,!--no-retrain-on-miss", o.retrain_on_miss, "a trained node that misses resumes learning")->group(g);
  app.add_option("--rule", o.rule, "reward rule: paper (docs/algorithm.md §3) or monotone (judged against the node's own pose; a rejected attempt is never stored)")
      ->check(CLI::IsMember({"paper", "monotone"}))->group(g);
  app.add_option("--spread", o.spread, "what a node tries before it walks: none (the paper), neighbours or component (a trained node's action "
                 "from its GNG cluster, once), taught (every taught action, nearest first, once per world cell), nearest "
                 "(taught's adoption, and a decision continues the newest search among the 8 nodes nearest to the "
                 "performance rather than among the GNG neighbours: under --descriptor statistics a gesture's nodes "
                 "search as one), shared (nearest's walk with taught's adoption, and a refused adoption is refused for "
                 "the 16 nodes nearest to the performance too)")
      ->check(CLI::IsMember(Names(kSpreads, SpreadName)))->group(g);
  app.add_option("--search", o.search, "how a node searches for its action: after a bad answer turn the heading by random "
                 "(theta + U(-d, d)) or alternate (+d, -d, +2d, -2d, ...); or region: every answer cuts the box of the world "
                 "the goal can lie in, and the next action halves it (needs --world turtlesim)")
      ->check(CLI::IsMember(Names(kHeadingSearches, HeadingSearchName)))->group(g);
  app.add_option("--region-settle", o.region_settle, "region search: a box no longer than this on either side is settled and "
                 "its centre tried, turtlesim units")->check(CLI::Range(0.01, 10.0))->group(g);
  app.add_option("--region-widen", o.region_widen, "region search: a settled box whose centre is not done grows to this many "
                 "times --region-settle around it (undoes a wrong answer)")->check(CLI::Range(1.0, 64.0))->group(g);
  app.add_option("--step-growth", o.step_growth, "step factor after a good answer (1: fixed steps)")->check(CLI::Range(1.0, 4.0))->group(g);
  app.add_option("--step-shrink", o.step_shrink, "step factor after a bad answer (1: fixed steps)")->check(CLI::Range(0.05, 1.0))->group(g);
  app.add_option("--step-min", o.step_min, "smallest adapted step, turtlesim units")->check(CLI::Range(0.001, 10.0))->group(g);
  app.add_option("--step-max", o.step_max, "largest adapted step, turtlesim units")->check(CLI::Range(0.001, 10.0))->group(g);
  app.add_option("--world", o.world, "clamp actions to the world: none, or turtlesim (11.09 x 11.09, spawn at the centre)")
      ->check(CLI::IsMember({"none", "turtlesim"}))->group(g);
  app.add_option("--init-heading", o.init_heading, "heading of a fresh node's first step")
      ->check(CLI::IsMember({"zero", "random"}))->capture_default_str()->group(g);
  app.add_option("--medium", o.medium, "the GNG's medium radius (docs/algorithm.md §4): linked neighbours within their mean distance (linked-mean), "
                 "within the network's mean edge length (edge-mean), or every node within that mean, linked or not (all-within)")
      ->check(CLI::IsMember(Names(kMediumRules, MediumRuleName)))->capture_default_str()->group(g);
  const char* n = "GNG (docs/algorithm.md §2; defaults are the paper's)";
  app.add_option("--eps-b", o.eps_b, "winner learning rate")->capture_default_str()->group(n);
  app.add_option("--eps-n", o.eps_n, "neighbour learning rate")->capture_default_str()->group(n);
  app.add_option("--lambda", o.lambda, "insert a node every lambda inputs")->check(CLI::Range(1, 1000000))->capture_default_str()->group(n);
  app.add_option("--alpha", o.alpha, "error decrease of q and f on insertion")->capture_default_str()->group(n);
  app.add_option("--beta", o.beta, "error decay per step")->capture_default_str()->group(n);
  app.add_option("--max-age", o.max_age, "edges older than this are removed")->check(CLI::Range(1, 253))->capture_default_str()->group(n);
  app.add_option("--error-decay", o.error_decay, "every-step (Fritzke, DemoGNG) or insertion (the paper's listing)")
      ->check(CLI::IsMember({"every-step", "insertion"}))->capture_default_str()->group(n);
  app.add_option("--removal", o.removal, "isolated nodes: one-per-step (DemoGNG's order) or all at once (Fritzke, Algorithm 1 line 12)")
      ->check(CLI::IsMember({"all", "one-per-step"}))->capture_default_str()->group(n);
}

void AddDataOptions(CLI::App& app, DataOptions& o, const std::string& descriptor) {
  const char* g = "Data (docs/algorithm.md §1, §9)";
  o.descriptor = descriptor;
  app.add_option("--descriptor", o.descriptor,
                 "what a window is described by: instants (the paper: five dynamic instants of one joint) or statistics "
                 "(beyond the paper: where both hands are, how far and how fast they move, relative to the body; "
                 "needs both hands, both shoulders and the shoulder and hip centres; kept by a model; docs/results.md "
                 "measures both)")
      ->check(CLI::IsMember({"instants", "statistics"}))->capture_default_str()->group(g);
  app.add_option("--joint", o.joint, "joint to follow: a name such as HAND_LEFT, or active-hand (default: HAND_RIGHT for MSRC-12, active-hand otherwise)")->group(g);
  app.add_option("--format", o.format, "stream format, detected from the content by default")
      ->check(CLI::IsMember({"auto", "msrc12", "kinect2", "beckon-csv"}))->capture_default_str()->group(g);
  app.add_option("--scaling", o.scaling, "coordinate scaling ranges: one pooled range or one per axis")
      ->check(CLI::IsMember({"pooled", "per-axis"}))->capture_default_str()->group(g);
  app.add_option("--evolution", o.evolution, "the 'evolution time': repeated Gaussian passes or Perona-Malik")
      ->check(CLI::IsMember({"linear", "pm"}))->capture_default_str()->group(g);
  app.add_option("--evolution-steps", o.evolution_steps, "evolution steps after the first smoothing pass")
      ->check(CLI::Range(0, 64))->capture_default_str()->group(g);
  app.add_option("--ideal-scaling", o.ideal_scaling, "ranges of an ideal dataset: the source's (docs/algorithm.md §9) or source-and-copies")
      ->check(CLI::IsMember({"source", "source-and-copies"}))->capture_default_str()->group(g);
  app.add_option("--descriptor-frame", o.descriptor_frame,
                 "describe the hand in sensor space (the paper) or body-relative: from the hip centre, in torso lengths, "
                 "so that a person standing elsewhere or of another size describes a gesture alike (needs HIP_CENTER and "
                 "SHOULDER_CENTER; kept by a model; docs/results.md measures it)")
      ->check(CLI::IsMember({"sensor", "body"}))->capture_default_str()->group(g);
  app.add_option("--gestures", o.gestures_json, "JSON file mapping recorded labels to gestures: {\"gestures\": {\"G3\": \"go_away\"}}")
      ->check(CLI::ExistingFile)->group(g);
}

EngineConfig MakeEngineConfig(const EngineOptions& o) {
  EngineConfig c;
  c.learner = PresetLearner(o.preset);
  auto given = [](const CLI::Option* opt) { return opt == nullptr || opt->count() > 0; };
  for (HeadingSearch s : kHeadingSearches) {
    if (o.search == HeadingSearchName(s)) c.learner.search = s;
  }
  // The few-rewards preset with a heading search walks as the preset did before its region
  // search: 90 degree turns, steps from 1 unit x1.5 / x0.5 within [0.05, 4].
  if (o.preset == kPresetFewRewards && c.learner.search != HeadingSearch::kRegion) c.learner = WithFewRewardsWalk(c.learner);
  if (given(o.delta_option)) c.learner.delta_max_rad = static_cast<float>(o.delta_max_deg * 3.14159265358979323846 / 180.0);
  if (given(o.step_len_option)) c.learner.step_len = static_cast<float>(o.step_len);
  if (given(o.strict_option)) c.learner.strict_q = o.strict_q;
  if (given(o.retrain_option)) c.learner.retrain_on_miss = o.retrain_on_miss;
  if (!o.rule.empty()) c.learner.rule = o.rule == "monotone" ? UpdateRule::kMonotone : UpdateRule::kPaper;
  if (!o.spread.empty()) {
    for (Spread s : kSpreads) {
      if (o.spread == SpreadName(s)) c.learner.spread = s;
    }
  }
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
  c.learner.init_heading = o.init_heading == "random" ? InitHeading::kRandom : InitHeading::kZero;
  for (MediumRule m : kMediumRules) {
    if (o.medium == MediumRuleName(m)) c.learner.medium = m;
  }
  c.gng.eps_b = static_cast<float>(o.eps_b);
  c.gng.eps_n = static_cast<float>(o.eps_n);
  c.gng.lambda = static_cast<std::uint32_t>(o.lambda);
  c.gng.alpha = static_cast<float>(o.alpha);
  c.gng.beta = static_cast<float>(o.beta);
  c.gng.max_age = static_cast<std::uint8_t>(o.max_age);
  c.gng.decay = o.error_decay == "insertion" ? ErrorDecay::kInsertionSteps : ErrorDecay::kEveryStep;
  c.gng.removal = o.removal == "all" ? IsolatedRemoval::kAll : IsolatedRemoval::kOnePerStep;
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
  d.scaling = o.scaling == "per-axis" ? Scaling::kPerAxis : Scaling::kPooled;
  d.descriptor.evolution = o.evolution == "pm" ? Evolution::kPeronaMalik : Evolution::kLinear;
  d.descriptor.evolution_steps = static_cast<std::uint8_t>(o.evolution_steps);
  d.descriptor.frame = o.descriptor_frame == "body" ? DescriptorFrame::kBody : DescriptorFrame::kSensor;
  d.descriptor.kind = o.descriptor == "statistics" ? DescriptorKind::kStatistics : DescriptorKind::kDynamicInstants;
  d.ideal_scaling = o.ideal_scaling == "source-and-copies" ? host::IdealScaling::kSourceAndCopies : host::IdealScaling::kSource;
  if (!o.gestures_json.empty()) d.gestures = host::GestureMap::FromJsonFile(o.gestures_json);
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
  auto field = [&out](const char* name, double a, double b) {
    if (a == b) return;
    char text[160];
    std::snprintf(text, sizeof text, "%s%s %.9g (model) vs %.9g (options)", out.empty() ? "" : "; ", name, a, b);
    out += text;
  };
#define BECKON_FIELD(path, last) field(#path, AsNumber(model.path), AsNumber(options.path));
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
