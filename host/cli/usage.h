#pragma once
// Usage errors of the `beckon` CLI: one exit code (kUsageExit) for all of them, and a hint for
// a near miss ("--run: did you mean --runs?").
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace beckon::cli {

/// The exit status of every usage error (unknown command or option, a bad value, a missing
/// argument), as getopt-style tools use; CLI11 would return 105, 106, 109, ...
inline constexpr int kUsageExit = 2;

/// The closest of `known` to `word` within an edit distance that makes a typo likely (1 for
/// words under 4 characters, 2 from 4 on), or "" if none is.
std::string Nearest(const std::string& word, const std::vector<std::string>& known);

/// " (did you mean --runs?)" for the unexpected arguments of a CLI11 error, from the options
/// of the subcommand being parsed (or of `app`); "" if nothing is close.
std::string DidYouMean(const CLI::App& app, const std::vector<std::string>& unexpected);

/// Checks every number option of `app` and its subcommands (CLI11's FLOAT, INT and UINT
/// options) before CLI11's own conversion and range checks, which would wrap "-1" into an
/// unsigned seed, saturate an overflowing one, read "010" as octal, take "nan" and call a
/// word "not in range": FLOAT options take finite decimal numbers only; INT options whole
/// numbers; UINT options whole numbers >= 0 that fit 64 bits. A bad value is a usage error
/// naming the option: "--runs: two is not a number".
void CheckNumbers(CLI::App& app);

/// CLI11's "not expected" message with the arguments in the order given (CLI11 2.1 lists them
/// in reverse); for any other error that comes with an unknown option, the unknown option first
/// ("spot has no option --threads"); `e.what()`
/// otherwise.
std::string ErrorText(const CLI::App& app, const CLI::Error& e);
/// The unparsed arguments of `app` and its subcommands that look like options ("--threads").
std::vector<std::string> UnknownOptions(const CLI::App& app);

}  // namespace beckon::cli
