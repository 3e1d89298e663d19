#pragma once
#include <CLI/CLI.hpp>

namespace beckon::cli {
// Each adds one subcommand to the app; the callback runs it and may throw (main reports
// any exception as one readable line and exits non-zero).
void AddDemo(CLI::App& app);
void AddExperiment(CLI::App& app);
void AddReplay(CLI::App& app);
void AddBench(CLI::App& app);
void AddTeach(CLI::App& app);
void AddSpot(CLI::App& app);
void AddPlay(CLI::App& app);
}  // namespace beckon::cli
