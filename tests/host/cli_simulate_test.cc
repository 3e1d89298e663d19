// `beckon teach --simulate` as a researcher runs it: one JSON object, the plots, and with
// --trace every performance as CSV that adds up to the JSON's figures and that
// tools/teaching_report reads back (issue 9, item 4).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_cli.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using beckon::test::TempDir;

namespace {

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string f;
  while (std::getline(in, f, ',')) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("teach --simulate --trace: the trace adds up to the JSON, row by row") {
  const TempDir dir;
  const std::string out = dir.Path("sim");
  const auto r = beckon::test::RunCli("teach --simulate perfect --runs 3 --threads 2 --json --trace --out " + out, dir);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["teacher"] == "perfect");
  CHECK(j["runs"] == 3);
  CHECK(j["preset"] == "few-rewards");
  CHECK(j["rule"] == "monotone");
  const double tolerance = j["tolerance"].get<double>();  // the learner's (few-rewards: its 1-unit step)
  CHECK(tolerance == 1.0);
  for (const auto& p : j["plots"]) CHECK(fs::file_size(p.get<std::string>()) > 0);
  const std::string trace = j["trace"].get<std::string>();
  CHECK(trace == out + "/teaching_perfect.csv");

  std::ifstream in(trace);
  std::string line;
  REQUIRE(std::getline(in, line));
  const std::vector<std::string> header = Fields(line);
  REQUIRE(header.size() == 18);
  CHECK(header.front() == "session_seed");
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t seed_c = col("session_seed"), gesture_c = col("gesture"), reward_c = col("reward"),
                    presses_c = col("presses"), taught_c = col("taught"), distance_c = col("goal_distance");
  REQUIRE(taught_c < header.size());
  // Per (session, gesture): each row is one press (the perfect teacher is never silent), the
  // count goes up by one, and the gesture ends taught with three ends in a row within the tolerance.
  std::map<std::pair<std::string, std::string>, std::vector<std::vector<std::string>>> rows;
  long n = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = Fields(line);
    REQUIRE(f.size() == header.size());
    CHECK(f[reward_c] != "silent");
    rows[{f[seed_c], f[gesture_c]}].push_back(f);
    ++n;
  }
  CHECK(n > 0);
  CHECK(rows.size() == 9);  // 3 sessions x 3 gestures
  std::map<std::string, std::vector<int>> presses;
  for (const auto& [key, of] : rows) {
    CAPTURE(key.first);
    CAPTURE(key.second);
    for (std::size_t i = 0; i < of.size(); ++i) {
      CHECK(std::stoi(of[i][presses_c]) == static_cast<int>(i) + 1);
      CHECK(of[i][taught_c] == (i + 1 == of.size() ? "1" : "0"));
    }
    REQUIRE(of.size() >= 3);
    for (std::size_t i = of.size() - 3; i < of.size(); ++i) CHECK(std::stod(of[i][distance_c]) <= tolerance);
    CHECK(of.back()[reward_c] == "done");
    presses[key.second].push_back(static_cast<int>(of.size()));
  }
  for (auto& [gesture, p] : presses) {
    CAPTURE(gesture);
    std::sort(p.begin(), p.end());
    REQUIRE(p.size() == 3);
    CHECK(j["gestures"][gesture]["median"].get<double>() == p[1]);  // the middle of three
    CHECK(j["gestures"][gesture]["taught"].get<double>() == 1.0);
  }

  // tools/teaching_report reads the trace back: the same medians, every gesture taught after
  // its first "done".
  const std::string command = std::string(BECKON_SOURCE_DIR) + "/tools/teaching_report " + trace;
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string table;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) table += buf;
  CHECK(::pclose(pipe) == 0);
  for (const auto& [gesture, p] : presses) {
    CAPTURE(table);
    std::stringstream lines(table);
    std::string row;
    bool found = false;
    while (std::getline(lines, row)) {
      std::stringstream cells(row);
      std::string name, sessions, median;
      cells >> name >> sessions >> median;
      if (name != gesture) continue;
      found = true;
      CHECK(sessions == "3");
      CHECK(std::stod(median) == p[1]);
    }
    CHECK(found);
  }

  // A rerun without --trace leaves no trace of the earlier run behind, and says so.
  const auto again = beckon::test::RunCli("teach --simulate perfect --runs 1 --out " + out, dir);
  CHECK(again.status == 0);
  CHECK_FALSE(fs::exists(trace));
  CHECK(again.err.find("removed") != std::string::npos);
  CHECK(again.out.find("median") != std::string::npos);  // the table
}

TEST_CASE("teach --simulate: the region search without a world is refused, with what to do instead") {
  const TempDir dir;
  const auto r = beckon::test::RunCli("teach --simulate perfect --runs 1 --world none --out " + dir.Path("x"), dir);
  CHECK(r.status != 0);
  CHECK(r.err.find("needs a world") != std::string::npos);
  CHECK(r.err.find("--search alternate") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.Path("x") + "/teaching_perfect.png"));
  // The walk it names instead runs without a world.
  const auto walk = beckon::test::RunCli("teach --simulate perfect --runs 1 --world none --search alternate --json --out " +
                                             dir.Path("y"), dir);
  CHECK(walk.status == 0);
  CHECK(nlohmann::json::parse(walk.out)["runs"] == 1);
}

TEST_CASE("teach --simulate --add-after: the first gestures alone, then one added at a time") {
  const TempDir dir;
  const std::string out = dir.Path("grow");
  const auto r = beckon::test::RunCli(
      "teach --simulate perfect --runs 2 --threads 1 --add-after 1 --growth grow --json --trace --out " + out, dir);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["add_after"] == 1);
  CHECK(j["gestures"]["come_closer"].contains("after_before_additions"));
  CHECK_FALSE(j["gestures"]["go_away"].contains("after_before_additions"));
  CHECK_FALSE(j["gestures"]["stop"].contains("after_before_additions"));
  // In every session: nothing but come closer until it is taught, then go away alone, then stop.
  std::ifstream in(j["trace"].get<std::string>());
  std::string line;
  REQUIRE(std::getline(in, line));
  const std::vector<std::string> header = Fields(line);
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::map<std::string, int> stage;  // per session: the gestures done so far
  const std::vector<std::string> order = {"come_closer", "go_away", "stop"};
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = Fields(line);
    REQUIRE(f.size() == header.size());
    int& done = stage[f[col("session_seed")]];
    REQUIRE(done < 3);
    CHECK(f[col("gesture")] == order[static_cast<std::size_t>(done)]);
    if (f[col("taught")] == "1") ++done;
    ++rows;
  }
  CHECK(rows > 0);
  for (const auto& [session, done] : stage) CHECK(done == 3);

  const auto refused = beckon::test::RunCli("teach --simulate perfect --runs 1 --add-after 3 --out " + out, dir);
  CHECK(refused.status == 2);
}
