// The protocol (docs/algorithm.md §6): a smoke run with every output file and the summary schema, a
// learning check on ideal data, and the CLI's error handling.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "experiments/experiment.h"
#include "temp_dir.h"

namespace beckon::host {
namespace {
namespace fs = std::filesystem;

Dataset Ideal(std::uint64_t seed) { return MakeIdeal(LoadRecorded(BundledLabanDir(), DatasetOptions{}), DatasetOptions{}, seed); }

// Runs a shell command; returns its exit status and its combined output.
int Run(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  output->clear();
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) *output += buf;
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_CASE("experiment: a smoke run writes every file, and summary.json follows the schema") {
  ExperimentOptions opt;
  opt.runs = 2;
  opt.epochs = 20;
  opt.seed = 5;
  const ExperimentResult r = RunExperiment(Ideal(5), opt);
  REQUIRE(r.results.size() == 6);
  const beckon::test::TempDir temp;
  const std::string dir = temp.path().string();
  const std::vector<std::string> files = WriteExperiment(r, dir);
  for (const char* f : {"summary.json", "curves.csv", "learning_curves.png", "learning_curves.svg",
                        "trajectories_gng_large.png", "trajectories_knn_k1.svg"}) {
    CAPTURE(f);
    CHECK(fs::exists(dir + "/" + f));
    CHECK(fs::file_size(dir + "/" + f) > 100);
  }
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["dataset"].get<std::string>() == r.dataset);
  CHECK(j["samples"].get<int>() == 750);
  CHECK(j["runs"].get<int>() == 2);
  CHECK(j["epochs"].get<int>() == 20);
  CHECK(j["seed"].get<int>() == 5);
  REQUIRE(j["results"].size() == 6);
  int knn = 0;
  for (const auto& e : j["results"]) {
    const std::string learner = e["learner"];
    const std::string radius = e["radius"];
    CHECK((learner == "gng" || learner == "knn"));
    CHECK((radius == "small" || radius == "medium" || radius == "large"));
    CHECK(e["cumulative_error"]["mean"].get<double>() > 0.0);
    CHECK(e["cumulative_error"]["std"].get<double>() >= 0.0);
    for (const char* g : {"come_closer", "go_away", "stop"}) CHECK(e["final_epoch_error"][g].get<double>() >= 0.0);
    if (learner == "knn") {
      ++knn;
      const int k = e["k"];
      CHECK(k == (radius == "small" ? 1 : radius == "medium" ? 3 : 5));
    } else {
      CHECK_FALSE(e.contains("k"));
    }
  }
  CHECK(knn == 3);
  // curves.csv: a header and one row per learner, epoch and gesture.
  std::ifstream csv(dir + "/curves.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line == "learner,radius,k,epoch,gesture,mean_error,std_error");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == 6 * 20 * 3);
  // The cumulative error is the sum over epochs and types of the per-type means.
  double sum = 0.0;
  for (const auto& row : r.results[0].curve_mean) sum += row[0] + row[1] + row[2];
  CHECK(sum == doctest::Approx(r.results[0].ce_mean));
  fs::remove_all(dir);
}

TEST_CASE("experiment: the same seed reproduces every figure, results do not depend on threads") {
  ExperimentOptions opt;
  opt.runs = 3;
  opt.epochs = 10;
  opt.learners = {{LearnerKind::kGng, Radius::kMedium}, {LearnerKind::kKnn, Radius::kLarge}};
  const Dataset d = Ideal(2);
  opt.threads = 1;
  const ExperimentResult a = RunExperiment(d, opt);
  opt.threads = 2;
  const ExperimentResult b = RunExperiment(d, opt);
  for (std::size_t l = 0; l < a.results.size(); ++l) CHECK(a.results[l].cumulative == b.results[l].cumulative);
  opt.seed = 99;
  const ExperimentResult c = RunExperiment(d, opt);
  CHECK(c.results[0].cumulative != a.results[0].cumulative);
}

TEST_CASE("experiment: on ideal data over 10 runs, large beats small for GNG and GNG beats kNN at every radius" *
          doctest::test_suite("slow")) {
  ExperimentOptions opt;
  opt.runs = 10;
  opt.seed = 1;
  const ExperimentResult r = RunExperiment(Ideal(1), opt);
  REQUIRE(r.results.size() == 6);
  auto ce = [&](LearnerKind k, Radius rad) {
    for (const LearnerResult& lr : r.results) {
      if (lr.spec.kind == k && lr.spec.radius == rad) return lr.ce_mean;
    }
    FAIL("missing learner");
    return 0.0;
  };
  MESSAGE(FormatTable(r));
  CHECK(ce(LearnerKind::kGng, Radius::kLarge) < ce(LearnerKind::kGng, Radius::kSmall));
  for (Radius rad : {Radius::kSmall, Radius::kMedium, Radius::kLarge}) {
    CAPTURE(RadiusName(rad));
    CHECK(ce(LearnerKind::kGng, rad) < ce(LearnerKind::kKnn, rad));
  }
  // No learning at all would cost about 250 epochs x 3 types x 5.59.
  CHECK(ce(LearnerKind::kGng, Radius::kLarge) < 0.25 * 250 * 3 * 5.586);
}

TEST_CASE("cli: experiment smoke run, and every error is one readable line with a non-zero exit" *
          doctest::test_suite("slow")) {
  const std::string cli = BECKON_CLI;
  const beckon::test::TempDir temp;
  const std::string dir = temp.path().string();
  std::string out;
  CHECK(Run(cli + " experiment --runs 1 --epochs 3 --learners gng --out " + dir, &out) == 0);
  CHECK(out.find("GNG large") != std::string::npos);
  CHECK(fs::exists(dir + "/summary.json"));

  const std::string bad_file = dir + "/broken.csv";
  std::ofstream(bad_file) << "timestamp_us,HAND_RIGHT.x,HAND_RIGHT.y,HAND_RIGHT.z\n0,1,2\n";
  struct Case {
    std::string args;
    std::string expect;
  };
  const Case cases[] = {
      {"experiment --data /no/such/folder", "no such file or folder"},
      {"experiment --runs 0", "--runs"},
      {"experiment --delta-max-deg 500", "--delta-max-deg"},
      {"replay " + bad_file, "broken.csv:2"},
      {"replay /no/such/file.csv", "file.csv"},
      {"frobnicate", "frobnicate"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const int status = Run(cli + " " + c.args, &out);
    CAPTURE(out);
    CHECK(status != 0);
    CHECK(out.find(c.expect) != std::string::npos);
    CHECK(out.find("terminate called") == std::string::npos);
  }
  // --help teaches with an example on every subcommand.
  for (const char* sub : {"demo", "experiment", "replay", "bench", "teach"}) {
    CAPTURE(sub);
    CHECK(Run(cli + " " + sub + " --help", &out) == 0);
    CHECK(out.find("Example") != std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace beckon::host
