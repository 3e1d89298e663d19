// beckon: teach a robot what a gesture means (Yanik et al. 2014, reimplemented).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "datasets/dataset.h"
#include "commands.h"
#include "usage.h"

int main(int argc, char** argv) {
  CLI::App app{
      "beckon - a gesture learning engine: recorded joint streams -> dynamic-instant descriptors ->\n"
      "Growing Neural Gas -> Q-Kohon action learning -> a turtlesim-compatible robot.\n\n"
      "Start with:   beckon demo\n"
      "Then try:     beckon experiment --data ../shared/data/msrc12 --runs 10\n",
      "beckon"};  // the usage lines say "beckon", not the path it was started by
  app.require_subcommand(1);
  // The version, and where this binary finds its data (an install: beside it; see README).
  app.set_version_flag("--version", [] {
    const beckon::host::DataDir data = beckon::host::FindDataDir();
    return std::string("beckon " BECKON_VERSION "\ndata: ") + data.path + " (" + data.source + ")";
  }, "print the version and the data folder in use, then exit");
  // Usage errors read like every other error: one line (--help still prints the full help),
  // with a hint for a near miss.
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    const std::string hint = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ? beckon::cli::DidYouMean(*a, a->remaining(true))
                                                                               : beckon::cli::DidYouMean(*a, beckon::cli::UnknownOptions(*a));
    return "beckon: error: " + beckon::cli::ErrorText(*a, e) + hint + " (see --help)\n";
  });
  beckon::cli::AddDemo(app);
  beckon::cli::AddExperiment(app);
  beckon::cli::AddReplay(app);
  beckon::cli::AddBench(app);
  beckon::cli::AddTeach(app);
  beckon::cli::AddSpot(app);
  beckon::cli::AddPlay(app);
  beckon::cli::CheckNumbers(app);
  std::string known;
  bool found = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    found = found || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !found) {
    const std::string hint = beckon::cli::DidYouMean(app, {argv[1]});
    std::fprintf(stderr, "beckon: error: unknown command '%s'%s (commands: %s; see beckon --help)\n", argv[1], hint.c_str(),
                 known.c_str());
    return beckon::cli::kUsageExit;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error one code, whatever CLI11's own would be.
    return app.exit(e) == 0 ? 0 : beckon::cli::kUsageExit;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "beckon: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
