#pragma once
// Options shared by the subcommands: the engine's tunables and the dataset settings, each
// with the paper's default (or, where the paper leaves it open, the INTERPRETED reading of
// docs/algorithm.md).
#include <CLI/CLI.hpp>

#include <string>

#include "beckon/engine.h"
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

struct EngineOptions {
  std::string preset = kPresetPaper;  ///< teach: few-rewards
  double delta_max_deg = 40.0;
  double step_len = 0.1;
  bool strict_q = false;
  bool retrain_on_miss = false;
  std::string init_heading = "zero";
  std::string medium = "linked-mean";
  std::string error_decay = "every-step";
  std::string removal = "one-per-step";
  double eps_b = 0.05;
  double eps_n = 0.0006;
  int lambda = 100;
  double alpha = 0.5;
  double beta = 0.0005;
  int max_age = 88;
  // Beyond the paper: unset ("" / NaN) means the preset's value.
  std::string rule;
  std::string spread;
  std::string search;
  std::string world;
  double step_growth = 0.0;
  double step_shrink = 0.0;
  double step_min = 0.0;
  double step_max = 0.0;
  double region_settle = 0.0;
  double region_widen = 0.0;
  /// The options AddEngineOptions registered, to tell given ones from the preset's.
  CLI::Option* step_len_option = nullptr;
  CLI::Option* delta_option = nullptr;
  CLI::Option* retrain_option = nullptr;
  CLI::Option* strict_option = nullptr;
};

struct DataOptions {
  std::string joint;  // empty: HAND_RIGHT for MSRC-12, active hand otherwise
  std::string format = "auto";
  std::string scaling = "pooled";
  std::string evolution = "linear";
  int evolution_steps = 7;
  std::string ideal_scaling = "source";
  std::string descriptor_frame = "sensor";
  std::string descriptor = "instants";  ///< the command's default: AddDataOptions
  std::string gestures_json;
};

/// Adds the engine options; `preset` is the command's default preset.
void AddEngineOptions(CLI::App& app, EngineOptions& o, const std::string& preset = kPresetPaper);
/// Adds the data options; `descriptor` is the command's default --descriptor (the paper's
/// "instants" for experiment and replay, "statistics" for teach and spot).
void AddDataOptions(CLI::App& app, DataOptions& o, const std::string& descriptor = "instants");
/// The preset's config with every option given on the command line applied on top.
EngineConfig MakeEngineConfig(const EngineOptions& o);
/// "paper" / "monotone", as --rule spells them.
const char* RuleName(UpdateRule r);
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
