#pragma once
// A model's settings against the command line's, in the user's terms: `--radius large (model)
// vs small (options)`, δmax in degrees as --delta-max-deg takes it. ConfigDifference
// (options.h) names raw config fields; this names the option that sets each one, so a user
// knows what to type. New options get one line in config_text.cc.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "beckon/engine.h"

namespace beckon::cli {

/// One setting in which a model differs from the options.
struct OptionDifference {
  std::string option;  ///< "--radius"; "" for a setting no option sets (the scaling ranges, ...)
  std::string text;    ///< "--radius large (model) vs small (options)"
};

/// Every difference between a model's config and the options' config: the settings an option
/// sets first, then the raw fields no option sets (ConfigDifference's terms).
std::vector<OptionDifference> OptionDifferences(const EngineConfig& model, const EngineConfig& options);

/// "a; b; c".
std::string JoinDifferences(const std::vector<OptionDifference>& differences);

/// A model keeps its own settings (replay and teach alike): the options it was learned with
/// replace the command line's. An option given explicitly on `cmd` that contradicts the model
/// is an error (std::runtime_error naming `path`, each option in its own terms); options left
/// at their defaults just take the model's values. Returns the differences that were
/// overridden silently (for a note).
std::vector<OptionDifference> RequireExplicitOptionsMatch(const CLI::App& cmd, const EngineConfig& model,
                                                          const EngineConfig& options, const std::string& path);

}  // namespace beckon::cli
