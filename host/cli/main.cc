// beckon: teach a robot what a gesture means (Yanik et al. 2014, reimplemented).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "beckon - a gesture learning engine: recorded joint streams -> dynamic-instant descriptors ->\n"
      "Growing Neural Gas -> Q-Kohon action learning -> a turtlesim-compatible robot.\n\n"
      "Start with:   beckon demo\n"
      "Then try:     beckon experiment --data ../shared/data/msrc12 --runs 10\n"};
  app.require_subcommand(1);
  // Usage errors read like every other error: one line (--help still prints the full help).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "beckon: error: " + std::string(e.what()) + " (see --help)\n";
  });
  beckon::cli::AddDemo(app);
  beckon::cli::AddExperiment(app);
  beckon::cli::AddReplay(app);
  beckon::cli::AddBench(app);
  beckon::cli::AddTeach(app);
  beckon::cli::AddSpot(app);
  beckon::cli::AddPlay(app);
  std::string known;
  bool found = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    found = found || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !found) {
    std::fprintf(stderr, "beckon: error: unknown command '%s' (commands: %s; see beckon --help)\n", argv[1], known.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "beckon: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
