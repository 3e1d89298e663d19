// The CLI's words for bad numbers and unexpected arguments (issue 23, item 6): each is a usage
// error (exit status 2) naming the option and what is wrong with the value, before any work.
#include <doctest/doctest.h>

#include <cstddef>
#include <initializer_list>
#include <string>

#include "run_cli.h"
#include "temp_dir.h"

using beckon::test::CliResult;
using beckon::test::RunCli;
using beckon::test::TempDir;

namespace {

const std::string kTake = std::string(BECKON_SOURCE_DIR) + "/host/data/kinect2-laban/Ges04_comehere.csv";

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// `beckon ARGS` is a usage error (exit status 2) whose stderr says each of `says`.
CliResult UsageError(const std::string& args, const TempDir& dir, std::initializer_list<std::string> says) {
  const CliResult r = RunCli(args, dir);
  CAPTURE(args);
  CAPTURE(r.err);
  CHECK(r.status == 2);
  for (const std::string& part : says) CHECK(Has(r.err, part));
  return r;
}

/// Every "robot.bkm" in `text` is followed by an "i" (the one model file extension).
bool ModelNamesEndInBkmi(const std::string& text, std::size_t* count) {
  *count = 0;
  for (std::size_t at = text.find("robot.bkm"); at != std::string::npos; at = text.find("robot.bkm", at + 1)) {
    ++*count;
    if (at + 9 >= text.size() || text[at + 9] != 'i') return false;
  }
  return true;
}

}  // namespace

TEST_CASE("cli words: a word where a number goes is 'not a number', not 'not in range'") {
  const TempDir dir;
  const CliResult r = UsageError("demo --runs two --out " + dir.Path("o"), dir, {"--runs: two is not a number"});
  CAPTURE(r.err);
  CHECK_FALSE(Has(r.err, "range"));
  CHECK(r.out.empty());
  (void)UsageError("experiment --epochs 1.5 --out " + dir.Path("o"), dir, {"--epochs: 1.5 is not a whole number"});
}

TEST_CASE("cli words: a seed below 0 or beyond 64 bits is refused, not wrapped, and the largest one is taken") {
  const TempDir dir;
  for (const char* seed : {"-1", "99999999999999999999", "18446744073709551616"}) {
    CAPTURE(seed);
    const CliResult r = UsageError(std::string("demo --runs 1 --epochs 1 --seed ") + seed + " --out " + dir.Path("o"), dir,
                                   {std::string("--seed: ") + seed + " is " + (seed[0] == '-' ? "negative" : "too large")});
    CHECK(r.out.empty());
  }
  const CliResult r = RunCli("demo --runs 1 --epochs 1 --seed 18446744073709551615 --out " + dir.Path("o"), dir);
  CAPTURE(r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(beckon::test::ReadText(dir.Path("o/summary.json")), "\"seed\": 18446744073709551615"));
}

TEST_CASE("cli words: a leading zero is decimal, not octal") {
  const TempDir dir;
  const CliResult r = RunCli("demo --runs 010 --epochs 1 --out " + dir.Path("o"), dir);
  CAPTURE(r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "10 runs x 6 learners"));
}

TEST_CASE("cli words: nan and inf are usage errors naming the option") {
  const TempDir dir;
  struct Case {
    std::string args;
    const char* option;
  };
  const std::string out = " --out " + dir.Path("o");
  for (const char* value : {"nan", "inf", "-inf"}) {
    for (const Case& c : {Case{"experiment --runs 1 --epochs 1 --eps-b " + std::string(value) + out, "--eps-b"},
                          Case{"experiment --runs 1 --epochs 1 --delta-max-deg " + std::string(value) + out, "--delta-max-deg"},
                          Case{"teach --simulate perfect --runs 1 --rate " + std::string(value), "--rate"},
                          Case{"play " + kTake + " --to - --speed " + std::string(value), "--speed"}}) {
      CAPTURE(c.args);
      const CliResult r = UsageError(c.args, dir, {std::string(c.option) + ": " + value + " is not a finite number"});
      CAPTURE(r.err);
      CHECK_FALSE(Has(r.err, "--step-min"));  // not blamed on another option
      CHECK(r.out.empty());                   // nothing ran, nothing played
    }
  }
}

TEST_CASE("cli words: unexpected arguments are listed in the order given") {
  const TempDir dir;
  (void)UsageError("demo 2 --run", dir, {"not expected: 2 --run", "did you mean --runs"});
  (void)UsageError("experiment a b c", dir, {"not expected: a b c"});
}

TEST_CASE("cli words: the usage line names beckon, not the path it was started by") {
  const TempDir dir;
  for (const char* command : {"demo", "teach", "replay"}) {
    CAPTURE(command);
    const CliResult r = RunCli(std::string(command) + " --help", dir);
    CHECK(r.status == 0);
    CHECK(Has(r.out, std::string("Usage: beckon ") + command));
    CHECK_FALSE(Has(r.out, BECKON_CLI));
  }
}

TEST_CASE("cli words: the replay example and teach name the model file alike (.bkmi)") {
  const TempDir dir;
  for (const char* command : {"replay", "teach"}) {
    CAPTURE(command);
    const CliResult r = RunCli(std::string(command) + " --help", dir);
    REQUIRE(r.status == 0);
    std::size_t count = 0;
    CHECK(ModelNamesEndInBkmi(r.out, &count));
    CHECK(count > 0);
  }
}
