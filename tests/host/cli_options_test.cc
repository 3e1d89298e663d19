// The CLI's options come from the registry (beckon/options.h): each command's --help shows
// every registered option with the registry's help line and its table's values, and a value of
// every table is taken where it belongs and named in the summary as the table spells it.
#include <doctest/doctest.h>

#include <string>

#include "beckon/options.h"
#include "run_cli.h"
#include "temp_dir.h"

using beckon::test::CliResult;
using beckon::test::RunCli;
using beckon::test::TempDir;
namespace options = beckon::options;

namespace {

bool HelpHas(const std::string& help, const std::string& part) { return help.find(part) != std::string::npos; }

// "--spread TEXT:{none,neighbours,...}" and the help line, as CLI11 prints an IsMember choice.
template <class E, std::size_t kN>
void CheckChoice(const std::string& help, const options::Choice<E, kN>& c) {
  std::string choices = std::string(c.name) + " TEXT:{";
  for (std::size_t i = 0; i < kN; ++i) choices += std::string(i == 0 ? "" : ",") + c.values[i].text;
  CAPTURE(choices);
  CHECK(HelpHas(help, choices + "}"));
  CHECK(HelpHas(help, c.help));
}

void CheckNumber(const std::string& help, const options::Number& n) {
  CAPTURE(n.name);
  CHECK(HelpHas(help, std::string(n.name) + " "));
  CHECK(HelpHas(help, n.help));
}

}  // namespace

TEST_CASE("cli options: --help shows the registry's options, values and help") {
  TempDir dir;
  for (const char* command : {"experiment", "teach", "replay", "spot"}) {
    CAPTURE(command);
    const CliResult r = RunCli(std::string(command) + " --help", dir);
    REQUIRE(r.status == 0);
    CheckChoice(r.out, options::kSpreadOption);
    CheckChoice(r.out, options::kSearchOption);
    CheckChoice(r.out, options::kMediumOption);
    CheckChoice(r.out, options::kRuleOption);
    CheckChoice(r.out, options::kErrorDecayOption);
    CheckChoice(r.out, options::kRemovalOption);
    CheckChoice(r.out, options::kGrowthOption);
    CheckChoice(r.out, options::kDescriptorOption);
    CheckChoice(r.out, options::kDescriptorFrameOption);
    CheckChoice(r.out, options::kEvolutionOption);
    CheckChoice(r.out, options::kScalingOption);
    for (const options::Number* n : {&options::kStepGrowth, &options::kRegionSettle, &options::kLambda, &options::kMaxAge,
                                     &options::kEvolutionSteps, &options::kEpsB}) {
      CheckNumber(r.out, *n);
    }
    if (std::string(command) != "experiment") CheckChoice(r.out, options::kRadiusOption);
    if (std::string(command) == "spot") {
      CheckChoice(r.out, options::kSpotterOption);
      CheckChoice(r.out, options::kCentreOption);
      CheckNumber(r.out, options::kSmooth);
    }
  }
}

TEST_CASE("cli options: --spread's help names the nodes a nearest decision follows (kFollowNearest)") {
  TempDir dir;
  const CliResult r = RunCli("teach --help", dir);
  REQUIRE(r.status == 0);
  CHECK(HelpHas(r.out, "among the " + std::to_string(beckon::kFollowNearest) + " nodes nearest"));
}

TEST_CASE("cli options: a bound of the registry is the CLI's: the value at it is taken, past it refused") {
  TempDir dir;
  const auto hi = [](const options::Bounds& b) { return std::to_string(static_cast<int>(b.hi)); };
  const std::string base = "experiment --runs 1 --epochs 1 --pretrain-epochs 1 --learners knn --out " + dir.Path("out");
  CHECK(RunCli(base + " --max-age " + hi(options::kMaxAgeBounds), dir).status == 0);
  const CliResult past = RunCli(base + " --max-age " + std::to_string(static_cast<int>(options::kMaxAgeBounds.hi) + 1), dir);
  CHECK(past.status == 2);
  CHECK(HelpHas(past.err, "--max-age"));
}

TEST_CASE("cli options: every --spread and --search value is taken and named in summary.json as spelled") {
  TempDir dir;
  for (const auto& s : options::kSpread) {
    CAPTURE(s.text);
    const std::string out = dir.Path(std::string("spread-") + s.text);
    // nearest reads the statistics descriptor's space; the region search needs a world.
    const CliResult r = RunCli(std::string("experiment --runs 1 --epochs 1 --pretrain-epochs 1 --learners gng --spread ") +
                                   s.text + " --search alternate --out " + out,
                               dir);
    REQUIRE(r.status == 0);
    CHECK(HelpHas(beckon::test::ReadText(out + "/summary.json"), std::string("\"spread\": \"") + s.text + "\""));
  }
  for (const auto& s : options::kSearch) {
    CAPTURE(s.text);
    const std::string out = dir.Path(std::string("search-") + s.text);
    const CliResult r = RunCli(std::string("experiment --runs 1 --epochs 1 --pretrain-epochs 1 --learners gng --world turtlesim "
                                           "--search ") + s.text + " --out " + out,
                               dir);
    REQUIRE(r.status == 0);
    CHECK(HelpHas(beckon::test::ReadText(out + "/summary.json"), std::string("\"search\": \"") + s.text + "\""));
  }
}
