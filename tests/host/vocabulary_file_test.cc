// Vocabulary files (--vocabulary, issue 26): every refusal names the file, the JSON path and
// the reason; the shipped seven-gesture file; the commands report the vocabulary's gestures;
// --data with several folders.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "datasets/dataset.h"
#include "run_cli.h"
#include "temp_dir.h"

namespace beckon::host {
namespace {

const std::string kSeven = std::string(BECKON_SOURCE_DIR) + "/host/data/vocabularies/msrc12-seven.json";

// One gesture's JSON text.
std::string G(const std::string& key, const std::string& labels, double x = 1.0, double y = 1.0, double deg = 0.0,
              const std::string& extra = "") {
  return R"({"key": ")" + key + R"(", "title": ")" + key + R"( title", "labels": [)" + labels + R"(], "goal": {"x": )" +
         std::to_string(x) + R"(, "y": )" + std::to_string(y) + R"(, "theta_deg": )" + std::to_string(deg) + "}" + extra + "}";
}

std::string Refusal(const std::string& text) {
  try {
    (void)GestureMap::FromVocabularyJson(text, "v.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_CASE("vocabulary file: each refusal names the file, the place and the reason") {
  std::string r = Refusal(R"({"gestures": [)" + G("a", R"("G1")") + ", " + G("a", R"("G2")") + "]}");
  CHECK(Has(r, "v.json: gestures[1].key: "));
  CHECK(Has(r, "duplicate key"));
  r = Refusal(R"({"gestures": [)" + G("a", R"("G1", "G2")") + ", " + G("b", R"("g2")") + "]}");
  CHECK(Has(r, "v.json: gestures[1].labels[0]: "));
  CHECK(Has(r, "in two gestures (gestures[0].labels[1] too)"));
  std::string nine;
  for (int i = 0; i < 9; ++i) nine += (i > 0 ? ", " : "") + G("g" + std::to_string(i), "\"L" + std::to_string(i) + "\"");
  r = Refusal(R"({"gestures": [)" + nine + "]}");
  CHECK(Has(r, "v.json: gestures: 9 gestures, more than the capacity of 8"));
  r = Refusal(R"({"gestures": [)" + G("far", R"("G1")", 5.6, 0.0) + "]}");
  CHECK(Has(r, "v.json: gestures[0].goal: the goal is outside the world"));
  r = Refusal(R"({"gestures": [)" + G("a", R"("G1")") + ", " + G("far", R"("G2")", 0.0, -6.0) + "]}");
  CHECK(Has(r, "gestures[1].goal: the goal is outside the world"));
  r = Refusal(R"({"gestures": [)" + G("a", R"("G1")") + R"(], "colour": "red"})");
  CHECK(Has(r, "v.json: colour: unknown field"));
  r = Refusal(R"({"gestures": [)" + G("a", R"("G1")", 1, 1, 0, R"(, "speed": 2)") + "]}");
  CHECK(Has(r, "v.json: gestures[0].speed: unknown field"));
  r = Refusal(R"({"gestures": [{"key": "a", "title": "a", "labels": [], "goal": {"x": 1, "y": 1, "theta": 0}}]})");
  CHECK(Has(r, "v.json: gestures[0].goal.theta: unknown field"));
  r = Refusal(R"({"gestures": [{"key": "a", "title": "a", "labels": []}]})");
  CHECK(Has(r, "v.json: gestures[0].goal: missing"));
  r = Refusal(R"({"gestures": [{"key": "", "title": "a", "labels": [], "goal": {"x": 1, "y": 1, "theta_deg": 0}}]})");
  CHECK(Has(r, "v.json: gestures[0].key: "));
  r = Refusal(R"({"gestures": [)" + G("a", "3") + "]}");
  CHECK(Has(r, "v.json: gestures[0].labels[0]: not a non-empty string"));
  r = Refusal(R"({"gestures": []})");
  CHECK(Has(r, "v.json: gestures: no gestures"));
  r = Refusal(R"({"gestures": {"G3": "go_away"}})");  // a --gestures file is not a vocabulary
  CHECK(Has(r, "v.json: gestures: missing or not an array"));
  r = Refusal("{ not json");
  CHECK(Has(r, "v.json: not valid JSON"));
  // A file that cannot be opened says so with its path.
  CHECK_THROWS_WITH_AS(GestureMap::FromVocabularyFile("/nonexistent/v.json"), doctest::Contains("/nonexistent/v.json"),
                       std::runtime_error);
}

TEST_CASE("vocabulary file: the shipped seven MSRC-12 gestures") {
  const GestureMap m = GestureMap::FromVocabularyFile(kSeven);
  REQUIRE(m.size() == 7);
  // The paper's three first, as the default mapping has them (G11, G3, G6), then G1, G5, G8, G10.
  for (std::size_t g = 0; g < kPaperGestures; ++g) {
    const auto gesture = static_cast<Gesture>(g);
    CHECK(std::string(m.Key(gesture)) == GestureKey(gesture));
    CHECK(std::abs(m.GoalOf(gesture).theta - kTableIGoals[g].theta) < 1e-6F);
    CHECK(m.GoalOf(gesture).x == kTableIGoals[g].x);
  }
  CHECK(m.Lookup("G11") == Gesture::kComeCloser);
  CHECK(m.Lookup("G3") == Gesture::kGoAway);
  CHECK(m.Lookup("G6") == Gesture::kStop);
  CHECK(m.Lookup("G1") == static_cast<Gesture>(3));
  CHECK(m.Lookup("G5") == static_cast<Gesture>(4));
  CHECK(m.Lookup("G8") == static_cast<Gesture>(5));
  CHECK(m.Lookup("G10") == static_cast<Gesture>(6));
  CHECK(m.Lookup("throw") == static_cast<Gesture>(5));
  CHECK_FALSE(m.Lookup("Ges04_comehere").has_value());  // the defaults are replaced, not extended
  const Goal& g1 = m.GoalOf(static_cast<Gesture>(3));
  CHECK(g1.x == -3.95F);
  CHECK(g1.y == 3.95F);
  CHECK(std::abs(g1.theta - 2.3561945F) < 1e-6F);
  CHECK(std::abs(std::abs(m.GoalOf(static_cast<Gesture>(6)).theta) - 3.14159265F) < 1e-6F);
}

TEST_CASE("vocabulary file: the commands count and report the vocabulary's gestures") {
  const beckon::test::TempDir dir;
  // The bundled Laban takes and a copy of one under another name: four gestures, four exemplars.
  std::filesystem::create_directories(dir.Path("takes"));
  for (const char* t : {"Ges01_wavehand", "Ges04_comehere", "Ges05_demopoint"}) {
    std::filesystem::copy_file(BundledLabanDir() + "/" + t + ".csv", dir.Path(std::string("takes/") + t + ".csv"));
  }
  std::filesystem::copy_file(BundledLabanDir() + "/Ges01_wavehand.csv", dir.Path("takes/Ges02_balancinghands.csv"));
  const std::string four = dir.Write("four.json", R"({"gestures": [)" + G("come_closer", R"("Ges04_comehere")", 3.95, 3.95, 45) +
                                                      ", " + G("go_away", R"("Ges01_wavehand")", 3.95, -3.95, 315) + ", " +
                                                      G("stop", R"("Ges05_demopoint")", -3.95, -3.95, 225) + ", " +
                                                      G("balance", R"("Ges02_balancinghands")", 0, 4.5, 90) + "]}");
  auto r = beckon::test::RunCli("teach --simulate perfect --data ideal:" + dir.Path("takes") + " --runs 2 --json --vocabulary " + four + " --out " +
                                    dir.Path("t"),
                                dir);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["gestures"].size() == 4);
  CHECK(j["gestures"].contains("balance"));
  CHECK(j["gestures"]["balance"].contains("median"));
  r = beckon::test::RunCli("experiment --data ideal:" + dir.Path("takes") + " --runs 1 --epochs 2 --learners gng --vocabulary " + four + " --out " +
                               dir.Path("e"),
                           dir);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "samples (come_closer title 250, go_away title 250, stop title 250, balance title 250)"));
  const nlohmann::json s = nlohmann::json::parse(beckon::test::ReadText(dir.Path("e/summary.json")));
  CHECK(s["samples_per_type"].size() == 4);
  CHECK(s["results"][0]["final_epoch_error"].contains("balance"));
  // Refused together with --gestures (a usage error), and a bad file names itself.
  const std::string map = dir.Write("map.json", R"({"gestures": {"G3": "stop"}})");
  r = beckon::test::RunCli("experiment --data ideal --runs 1 --gestures " + map + " --vocabulary " + four, dir);
  CHECK(r.status == 2);
  CHECK(Has(r.err, "--vocabulary"));
  const std::string bad = dir.Write("bad.json", R"({"gestures": [)" + G("a", R"("G1")") + ", " + G("a", R"("G2")") + "]}");
  r = beckon::test::RunCli("teach --simulate perfect --data ideal --runs 1 --vocabulary " + bad, dir);
  CHECK(r.status == 1);
  CHECK(Has(r.err, bad + ": gestures[1].key: "));
}

TEST_CASE("dataset: --data a,b reads one dataset from several folders") {
  const beckon::test::TempDir dir;
  const std::string laban = BundledLabanDir();
  const std::vector<std::string> one = RecordingFiles(laban);
  const std::vector<std::string> two = RecordingFiles(laban + "," + laban);
  CHECK(two.size() == 2 * one.size());
  CHECK(std::equal(one.begin(), one.end(), two.begin()));
  CHECK_THROWS_WITH_AS(RecordingFiles(laban + ","), doctest::Contains("empty folder name"), std::runtime_error);
  CHECK_THROWS_WITH_AS(RecordingFiles(laban + ",/nonexistent"), doctest::Contains("/nonexistent: no such file"),
                       std::runtime_error);
}

}  // namespace
}  // namespace beckon::host
