// The CLI's --model option (experiment saves, replay loads and saves back) and its errors:
// every bad model file, recording or option is one "beckon: error: ..." line and a non-zero
// exit, never a crash.
#include <doctest/doctest.h>

#include "run_cli.h"
#include "temp_dir.h"
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "beckon/model_image.h"

namespace fs = std::filesystem;

namespace {

using beckon::test::TempDir;

using Result = beckon::test::CliResult;

Result Run(const std::string& args, const TempDir& dir) { return beckon::test::RunCli(args, dir); }

std::vector<char> Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The size of a GNG model file: the core's own constant, not a number read off the program.
constexpr std::size_t kGngImageBytes = beckon::image::GngImageBytes(beckon::kMaxNodes);  // saved without a vocabulary
const std::string kTake = std::string(BECKON_SOURCE_DIR) + "/host/data/kinect2-laban/Ges04_comehere.csv";

}  // namespace

TEST_CASE("cli: experiment --model saves run 0 of GNG large, replay --model continues from it and saves back" *
          doctest::test_suite("slow")) {
  const TempDir dir;
  const std::string model = dir.Path("robot.bkm");
  Result r = Run("experiment --runs 1 --epochs 3 --out " + dir.Path("x") + " --model " + model, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("wrote the model of GNG large, run 0 (" + std::to_string(kGngImageBytes) + " bytes) to " + model) != std::string::npos);
  REQUIRE(fs::file_size(model) == kGngImageBytes);
  const std::vector<char> learned = Bytes(model);
  CHECK(std::string(learned.begin(), learned.begin() + 4) == "BKMI");

  // The same seed gives the same model.
  r = Run("experiment --runs 1 --epochs 3 --learners gng --out " + dir.Path("y") + " --model " + dir.Path("again.bkm"), dir);
  REQUIRE(r.status == 0);
  CHECK(Bytes(dir.Path("again.bkm")) == learned);

  r = Run("replay --model " + model + " " + kTake, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("loaded model " + model) != std::string::npos);
  CHECK(r.err.find("saved model " + model) != std::string::npos);
  CHECK(r.out.find("come_closer") != std::string::npos);
  const std::vector<char> continued = Bytes(model);
  CHECK(continued.size() == learned.size());
  CHECK(continued != learned);  // it learned from the take
  CHECK_FALSE(fs::exists(model + ".tmp"));

  // A new model file is created (the scaling ranges come from the files then).
  r = Run("replay --model " + dir.Path("fresh.bkm") + " " + kTake, dir);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("loaded model") == std::string::npos);
  CHECK(fs::file_size(dir.Path("fresh.bkm")) == kGngImageBytes);

  // kNN only: the model of kNN k=5.
  r = Run("experiment --runs 1 --epochs 2 --learners knn --out " + dir.Path("z") + " --model " + dir.Path("knn.bkm"), dir);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("wrote the model of kNN k=5, run 0") != std::string::npos);
  // ... which replay (a GNG engine) refuses by name.
  r = Run("replay --model " + dir.Path("knn.bkm") + " " + kTake, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("wrong-model-kind") != std::string::npos);
}

TEST_CASE("cli: a bad model file, option or recording is one error line and a non-zero exit" *
          doctest::test_suite("slow")) {
  const TempDir dir;
  const std::string model = dir.Path("m.bkm");
  REQUIRE(Run("experiment --runs 1 --epochs 2 --learners gng --out " + dir.Path("x") + " --model " + model, dir).status == 0);
  const std::vector<char> good = Bytes(model);
  auto write = [&](const std::string& name, const std::vector<char>& bytes) {
    std::ofstream(dir.Path(name), std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return dir.Path(name);
  };
  std::vector<char> flipped = good;
  flipped[5000] = static_cast<char>(flipped[5000] ^ 0x40);
  const std::string garbage = write("garbage.bkm", std::vector<char>(3000, '\x17'));
  struct Case {
    std::string args;
    std::string expect;
  };
  const Case cases[] = {
      {"replay --model " + write("trunc.bkm", std::vector<char>(good.begin(), good.begin() + 777)) + " " + kTake,
       "truncated-image"},
      {"replay --model " + write("flip.bkm", flipped) + " " + kTake, "bad-checksum"},
      {"replay --model " + garbage + " " + kTake, "bad-magic"},
      {"replay --model " + write("empty.bkm", {}) + " " + kTake, "truncated-image"},
      {"replay --model " + dir.Path("x") + " " + kTake, "is a folder, not a model file"},
      {"replay --model " + write("big.bkm", std::vector<char>(100000, 'B')) + " " + kTake, "bad-magic"},
      {"replay --model " + model + " --radius small " + kTake,
       "the model was learned with other settings: --radius large (model) vs small (options)"},
      {"replay --model " + model + " --evolution pm " + kTake, "--evolution linear (model) vs pm (options)"},
      {"replay --model " + dir.Path("no/such/dir/m.bkm") + " " + kTake, "no/such/dir: the folder is not there"},
      {"experiment --runs 1 --epochs 1 --out " + dir.Path("y") + " --model " + dir.Path("no/such/m.bkm"), "no/such: the folder is not there"},
      {"replay " + garbage, "binary data"},
      {"replay --hop 0 " + kTake, "--hop"},
      {"demo --runs 0", "--runs"},
      {"experiment --epochs x", "--epochs"},
      {"bench --frobnicate", "--frobnicate"},
      {"replay", "files is required"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Result r = Run(c.args, dir);
    CAPTURE(r.err);
    CHECK(r.status != 0);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(r.err.rfind("beckon: error: ") != std::string::npos);
    // One line: the error ends the output, nothing after it.
    const std::size_t at = r.err.rfind("beckon: error: ");
    CHECK(r.err.find('\n', at) == r.err.size() - 1);
    CHECK(r.err.find("terminate called") == std::string::npos);
  }
  CHECK(Bytes(model) == good);  // refused loads never touch the file
}
