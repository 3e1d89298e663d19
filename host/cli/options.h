#pragma once
// Options shared by the subcommands: the engine's tunables and the dataset settings, each
// with the paper's default (or, where the paper leaves it open, the INTERPRETED reading of
// docs/algorithm.md).
#include <CLI/CLI.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "beckon/engine.h"
#include "beckon/options.h"
#include "datasets/dataset.h"
#include "experiments/experiment.h"

namespace beckon::cli {

/// The learner presets (docs/algorithm.md, "Extension: the monotone rule and few-reward
/// teaching"): `paper` is the paper's learner as docs/algorithm.md §3 reads it; `few-rewards`
/// combines the options that teach with the fewest presses (docs/results.md). Options given on
/// the command line override the preset's values.
inline constexpr const char* kPresetPaper = "paper";
inline constexpr const char* kPresetFewRewards = "few-rewards";

/// The learner settings of a preset (radius and knn_k are left as LearnerConfig's defaults).
LearnerConfig PresetLearner(const std::string& preset);

// --- options from the registry (beckon/options.h): its name, help, bounds and choices ----------

/// The spellings of a table, in its order (CLI::IsMember's list).
template <class E, std::size_t kN>
std::vector<std::string> Texts(const options::Spelling<E> (&table)[kN]) {
  std::vector<std::string> texts;
  for (const options::Spelling<E>& s : table) texts.emplace_back(s.text);
  return texts;
}
/// The value `text` spells in the table; std::invalid_argument for anything else (the CLI's
/// IsMember check has refused it before).
template <class E, std::size_t kN>
E ParseChoice(const options::Spelling<E> (&table)[kN], const std::string& text) {
  E value{};
  if (!options::Parse(table, text.c_str(), &value)) throw std::invalid_argument("unknown value " + text);
  return value;
}
/// An enum option: its name, help and choices.
template <class E, std::size_t kN>
CLI::Option* AddChoice(CLI::App& app, const options::Choice<E, kN>& c, std::string& value) {
  return app.add_option(c.name, value, c.help)->check(CLI::IsMember(Texts(c.values)));
}
/// A number option: its name, help and (where it has them) bounds, checked as T.
template <class T>
CLI::Option* AddNumber(CLI::App& app, const options::Number& n, T& value) {
  CLI::Option* o = app.add_option(n.name, value, n.help);
  if (n.bounds != nullptr) o->check(CLI::Range(static_cast<T>(n.bounds->lo), static_cast<T>(n.bounds->hi)));
  return o;
}
inline CLI::Option* AddFlag(CLI::App& app, const options::Flag& f, bool& value) { return app.add_flag(f.name, value, f.help); }

// The defaults are the config structs' (gng.h, actions.h, descriptor.h), through the registry.
struct EngineOptions {
  std::string preset = kPresetPaper;  ///< teach: few-rewards
  double delta_max_deg = options::kDeltaMaxDeg.fallback;
  double step_len = options::kStepLen.fallback;
  bool strict_q = LearnerConfig{}.strict_q;
  bool retrain_on_miss = LearnerConfig{}.retrain_on_miss;
  std::string init_heading = options::Spell(options::kInitHeading, LearnerConfig{}.init_heading);
  std::string medium = options::Spell(options::kMedium, LearnerConfig{}.medium);
  std::string error_decay = options::Spell(options::kErrorDecay, GngConfig{}.decay);
  std::string removal = options::Spell(options::kRemoval, GngConfig{}.removal);
  std::string growth = options::Spell(options::kGrowth, GngConfig{}.growth);
  double eps_b = options::kEpsB.fallback;
  double eps_n = options::kEpsN.fallback;
  int lambda = static_cast<int>(options::kLambda.fallback);
  double alpha = options::kAlpha.fallback;
  double beta = options::kBeta.fallback;
  int max_age = static_cast<int>(options::kMaxAge.fallback);
  // Beyond the paper: unset ("" / 0) means the preset's value.
  std::string rule;
  std::string spread;
  std::string search;
  std::string world;
  double step_growth = 0.0, step_shrink = 0.0, step_min = 0.0, step_max = 0.0;  // the walk's steps
  double region_settle = 0.0, region_widen = 0.0;                              // the region search
  /// The options AddEngineOptions registered, to tell given ones from the preset's.
  CLI::Option* step_len_option = nullptr;
  CLI::Option* delta_option = nullptr;
  CLI::Option* retrain_option = nullptr;
  CLI::Option* strict_option = nullptr;
};

struct DataOptions {
  std::string joint;  // empty: HAND_RIGHT for MSRC-12, active hand otherwise
  std::string format = "auto";
  std::string scaling = options::Spell(options::kScaling, host::DatasetOptions{}.scaling);
  std::string evolution = options::Spell(options::kEvolution, DescriptorConfig{}.evolution);
  int evolution_steps = static_cast<int>(options::kEvolutionSteps.fallback);
  std::string ideal_scaling = "source";
  std::string descriptor_frame = options::Spell(options::kDescriptorFrame, DescriptorConfig{}.frame);
  std::string descriptor = options::Spell(options::kDescriptor, DescriptorConfig{}.kind);  ///< the command's: AddDataOptions
  std::string gestures_json;
  std::string vocabulary_json;  ///< --vocabulary FILE: the gestures as data (replaces --gestures)
};

/// Adds the engine options; `preset` is the command's default preset.
void AddEngineOptions(CLI::App& app, EngineOptions& o, const std::string& preset = kPresetPaper);
/// Adds the data options; `descriptor` is the command's default --descriptor (the paper's
/// "instants" for experiment and replay, "statistics" for teach and spot).
void AddDataOptions(CLI::App& app, DataOptions& o, const std::string& descriptor = options::Spell(options::kDescriptor, DescriptorKind::kDynamicInstants));
/// The preset's config with every option given on the command line applied on top.
EngineConfig MakeEngineConfig(const EngineOptions& o);
/// "paper" / "monotone", as --rule spells them (options::kRule).
inline const char* RuleName(UpdateRule r) { return options::Spell(options::kRule, r); }
host::DatasetOptions MakeDatasetOptions(const DataOptions& o);

/// `ideal` (the bundled Laban takes), `ideal:DIR` (medoids of a recorded folder) or a
/// recorded folder / file.
host::Dataset LoadDataset(const std::string& spec, const host::DatasetOptions& options, std::uint64_t seed);

/// Prints the dataset's skipped windows (how many, and the first few reasons) to stderr.
void ReportSkipped(const host::Dataset& d, bool verbose);

/// The config fields in which a model file's config (ReadModelImageConfig) differs from the
/// one the options give, as "gng.eps_b 0.05 (model) vs 0.06 (options); ...", or "" if none.
std::string ConfigDifference(const EngineConfig& model, const EngineConfig& options);

}  // namespace beckon::cli
