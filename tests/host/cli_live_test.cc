// The live commands end to end: beckon play into beckon spot --stream through a pipe and a
// loopback socket, hostile lines and a disconnect mid-line counted, and the stream spotted
// exactly as the file.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "run_cli.h"
#include "shared_data.h"
#include "spots.h"
#include "temp_dir.h"

namespace beckon::test {
namespace {

const std::string kCli = BECKON_CLI;
const std::string kData = std::string(BECKON_SHARED_DATA_DIR) + "/msrc12";
// Small training set: one subject, every gesture (keeps the Debug+ASan run short).
const std::string kTrain = " --train " + kData + " --train-subjects p01 --pretrain-epochs 5";
const std::string kTake = kData + "/P3_2_3_p02.csv";

// The take spotted from its file: what a stream of it must spot too (at least five spots).
Spots SpotTakeFile(const TempDir& dir) {
  int status = -1;
  Spots file = ParseSpots(RunBash(dir, kCli + " spot --json" + kTrain + " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  REQUIRE(file.spots.size() >= 5U);
  return file;
}

TEST_CASE("cli: play | spot --stream - spots what spot FILE spots, and counts the hostile lines") {
  BECKON_NEEDS_SHARED("msrc12");
  const TempDir dir;
  const Spots file = SpotTakeFile(dir);
  int status = -1;
  // The same take played as fast as possible, with hostile lines after every 100th frame.
  const std::string hostile = "awk '{print} NR % 100 == 0 {print \"garbage\"; print \"1,nan,2\"; printf \"%0100000d\\n\", 7}'";
  const std::string err = dir.Path("err.txt");
  const std::string pipeline = kCli + " play --speed 0 --to - " + kTake + " 2>/dev/null | " + hostile + " | " + kCli +
                               " spot --json --stream -" + kTrain + " 2>" + err;
  const Spots stream = ParseSpots(RunBash(dir, pipeline, &status));
  INFO(ReadText(err));
  REQUIRE(status == 0);
  CheckSameSpots(stream, file);
  CHECK(stream.summary["tags"] == file.summary["tags"]);
  CHECK(stream.summary["f1"] == file.summary["f1"]);
  const nlohmann::json report = StreamReport(ReadText(err));
  const std::size_t frames = report["frames"];
  CHECK(report["malformed"] == 3U * (frames / 100U));
  CHECK(ReadText(err).find("malformed: stdin:") != std::string::npos);
}

TEST_CASE("cli: spot --stream - reports a stall, keeps waiting, and spots the stream as if it had not stalled") {
  BECKON_NEEDS_SHARED("msrc12");
  const TempDir dir;
  const Spots file = SpotTakeFile(dir);
  int status = -1;
  const std::string wire = dir.Path("take.csv");
  (void)RunBash(dir, kCli + " play --speed 0 --to - " + kTake + " > " + wire + " 2>/dev/null", &status);
  REQUIRE(status == 0);
  // The sensor goes quiet for a second in the middle of the take, then sends the rest.
  const std::string err = dir.Path("err.txt");
  const std::string pipeline = "(head -n 1500 " + wire + "; sleep 1; tail -n +1501 " + wire + ") | " + kCli +
                               " spot --json --stall-ms 200 --stream -" + kTrain + " 2>" + err;
  const Spots stream = ParseSpots(RunBash(dir, pipeline, &status));
  const std::string log = ReadText(err);
  INFO(log);
  REQUIRE(status == 0);
  CHECK(log.find("nothing for 200 ms (stalled; still waiting)") != std::string::npos);
  CHECK(StreamReport(log)["malformed"] == 0U);
  CheckSameSpots(stream, file);
}

TEST_CASE("cli: spot --stream tcp:// takes a player, reports a disconnect mid-line, and takes the next") {
  BECKON_NEEDS_SHARED("msrc12");
  const TempDir dir;
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  const std::string url = "tcp://127.0.0.1:" + std::to_string(port);
  const std::string err = dir.Path("err.txt");
  const std::string robot = dir.Path("robot.jsonl");
  // spot listens; a first peer sends a header and half a row and vanishes; then play sends the take.
  int status = -1;
  const std::string script =
      kCli + " spot --json --connections 2 --stall-ms 300 --robot-out " + robot + " --stream " + url + kTrain + " > " +
      dir.Path("out.txt") + " 2>" + err + " & spot=$!\n" +
      "for i in $(seq 300); do printf 'timestamp_us,HIP_CENTER.x,HIP_CENTER.y,HIP_CENTER.z\\n33333,0.1' 2>/dev/null "
      "> /dev/tcp/127.0.0.1/" + std::to_string(port) + " && break; sleep 0.2; done\n" +
      kCli + " play --speed 0 --to " + url + " " + kTake + " 2>/dev/null\nwait $spot";
  (void)RunBash(dir, script, &status);
  const std::string log = ReadText(err);
  INFO(log);
  CHECK(log.find("stream: connected") != std::string::npos);
  CHECK(log.find("stream closed mid-line (9 bytes dropped)") != std::string::npos);
  CHECK(StreamReport(log)["malformed"] == 1U);  // the cut row; the played take is clean
  CHECK(status == 0);
  const Spots s = ParseSpots(ReadText(dir.Path("out.txt")));
  CHECK(s.spots.size() >= 5U);
  // Each accepted spot's velocity commands; none for the unknown ones.
  std::size_t accepted = 0;
  for (const nlohmann::json& j : s.spots) accepted += j["accepted"].get<bool>() ? 1U : 0U;
  const std::string commands = ReadText(robot);
  if (accepted > 0) {
    CHECK(commands.find("\"linear_x\"") != std::string::npos);
  } else {
    CHECK(commands.empty());
  }
}

}  // namespace

TEST_CASE("cli: spot --model keeps the pretrained model and its rejection threshold, and loaded it spots alike") {
  BECKON_NEEDS_SHARED("msrc12");
  BECKON_NEEDS_SHARED("msrc12-more");
  const TempDir dir;
  const std::string model = dir.Path("spot.bkmi");
  const std::string other = kData + "-more/P3_2_10_p02.csv";  // out-of-vocabulary movements
  int status = -1;
  // A threshold that makes some spots unknown, not all: the loaded model must judge them alike.
  // (One training person: the threshold comes from the training distances; a new person sits
  // farther, so the scale is above 1.)
  const std::string first = RunBash(dir, kCli + " spot --json --no-learn --reject-scale 1.5" + kTrain + " --model " + model + " " +
                                        kTake + " " + other + " 2>" + dir.Path("err1.txt"), &status);
  REQUIRE(status == 0);
  CHECK(ReadText(dir.Path("err1.txt")).find("saved model") != std::string::npos);
  // No --train: the model is loaded, its threshold with it (not the default scale 1 one).
  const std::string second =
      RunBash(dir, kCli + " spot --json --no-learn --no-save --model " + model + " " + kTake + " " + other + " 2>" + dir.Path("err2.txt"),
         &status);
  REQUIRE(status == 0);
  const std::string err2 = ReadText(dir.Path("err2.txt"));
  CHECK(err2.find("loaded model") != std::string::npos);
  CHECK(err2.find("pretraining") == std::string::npos);
  const Spots a = ParseSpots(first);
  const Spots b = ParseSpots(second);
  REQUIRE(a.spots.size() >= 5U);
  REQUIRE(a.spots.size() == b.spots.size());
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < a.spots.size(); ++i) {
    CHECK(a.spots[i]["distance"] == b.spots[i]["distance"]);
    CHECK(a.spots[i]["accepted"] == b.spots[i]["accepted"]);
    unknown += a.spots[i]["accepted"].get<bool>() ? 0U : 1U;
  }
  CHECK(unknown > 0U);
  CHECK(unknown < a.spots.size());
  // Without --train and without a model file there is nothing to spot with.
  (void)RunBash(dir, kCli + " spot --model " + dir.Path("none.bkmi") + " " + kTake + " 2>" + dir.Path("err3.txt"), &status);
  CHECK(status != 0);
  CHECK(ReadText(dir.Path("err3.txt")).find("--train is needed") != std::string::npos);
}

TEST_CASE("cli: spot --descriptor-frame body is kept by the model, describes otherwise, with spotted or tag windows") {
  BECKON_NEEDS_SHARED("msrc12");
  // The frame is an option of the paper's descriptor (statistics works in its own body frame).
  const TempDir dir;
  const std::string model = dir.Path("body.bkmi");
  int status = -1;
  const Spots sensor = ParseSpots(RunBash(dir, kCli + " spot --descriptor instants --json --no-learn" + kTrain + " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  const Spots body = ParseSpots(RunBash(dir, kCli + " spot --descriptor instants --json --no-learn --descriptor-frame body" + kTrain + " --model " + model +
                                       " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  // The spotter is the same (its extension is body-relative already); the descriptors are not.
  REQUIRE(body.spots.size() == sensor.spots.size());
  REQUIRE(!body.spots.empty());
  int same_distance = 0;
  for (std::size_t i = 0; i < body.spots.size(); ++i) {
    CHECK(body.spots[i]["decision_s"] == sensor.spots[i]["decision_s"]);
    same_distance += body.spots[i]["distance"] == sensor.spots[i]["distance"] ? 1 : 0;
  }
  CHECK(same_distance == 0);
  CHECK(body.summary["f1"] == sensor.summary["f1"]);
  // The model keeps its frame: asking for the sensor frame explicitly contradicts it.
  (void)RunBash(dir, kCli + " spot --descriptor instants --no-save --descriptor-frame sensor --model " + model + " " + kTake + " 2>" + dir.Path("err.txt"),
           &status);
  CHECK(status != 0);
  CHECK(ReadText(dir.Path("err.txt")).find("--descriptor-frame body (model) vs sensor (options)") != std::string::npos);
  // Tag-centred training windows are cut body-relative too: the same spots, other distances.
  const Spots tags = ParseSpots(RunBash(dir, kCli + " spot --descriptor instants --json --no-learn --descriptor-frame body --train-windows tags" + kTrain +
                                       " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  REQUIRE(tags.spots.size() == body.spots.size());
  int tags_same = 0;
  for (std::size_t i = 0; i < tags.spots.size(); ++i) tags_same += tags.spots[i]["distance"] == body.spots[i]["distance"] ? 1 : 0;
  CHECK(tags_same < static_cast<int>(tags.spots.size()));
}

TEST_CASE("cli: spot --joint active-hand: with the statistics descriptor the same spots as the default, refused with the paper's") {
  BECKON_NEEDS_SHARED("msrc12");
  const TempDir dir;
  int status = -1;
  const Spots plain = ParseSpots(RunBash(dir, kCli + " spot --json --no-learn" + kTrain + " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  const Spots active =
      ParseSpots(RunBash(dir, kCli + " spot --json --no-learn --joint active-hand" + kTrain + " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  REQUIRE(!plain.spots.empty());
  REQUIRE(active.spots.size() == plain.spots.size());
  for (std::size_t i = 0; i < plain.spots.size(); ++i) CHECK(active.spots[i]["decision_s"] == plain.spots[i]["decision_s"]);
  (void)RunBash(dir, kCli + " spot --json --descriptor instants --joint active-hand" + kTrain + " " + kTake + " 2>" + dir.Path("err.txt"),
           &status);
  CHECK(status != 0);
  CHECK(ReadText(dir.Path("err.txt")).find("active-hand cannot be followed live by --descriptor instants") != std::string::npos);
}
TEST_CASE("cli: spot --settle-frames decides a fallen movement later, --split-share splits; a stream spots alike; ranges checked") {
  BECKON_NEEDS_SHARED("msrc12");
  const TempDir dir;
  int status = -1;
  const std::string run = kCli + " spot --json --no-learn" + kTrain;
  const Spots plain = ParseSpots(RunBash(dir, run + " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  const Spots settled = ParseSpots(RunBash(dir, run + " --settle-frames 6 " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  // The same movements; those that ended by falling back decided 6 frames (0.2 s) later, those
  // held at the peak (push right's hold) at once, as before.
  REQUIRE(!plain.spots.empty());
  REQUIRE(settled.spots.size() == plain.spots.size());
  int later = 0;
  int same = 0;
  for (std::size_t i = 0; i < plain.spots.size(); ++i) {
    const double delay = settled.spots[i]["decision_s"].get<double>() - plain.spots[i]["decision_s"].get<double>();
    CAPTURE(i);
    CHECK(settled.spots[i]["start_s"] == plain.spots[i]["start_s"]);
    const bool six = delay > 0.2 - 1e-3 && delay < 0.2 + 1e-3;
    CHECK((six || delay == 0.0));
    later += six ? 1 : 0;
    same += delay == 0.0 ? 1 : 0;
  }
  CHECK(later > 0);
  CHECK(same > 0);
  const std::string both = " --settle-frames 6 --split-share 0.5";
  const Spots split = ParseSpots(RunBash(dir, run + both + " " + kTake + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  CHECK(split.spots.size() > plain.spots.size());  // the dips inside a repetition split it
  // Piped, the new settings spot exactly what the file does.
  const Spots stream = ParseSpots(RunBash(
      dir, kCli + " play --speed 0 --to - " + kTake + " 2>/dev/null | " + run + both + " --stream - 2>/dev/null", &status));
  REQUIRE(status == 0);
  CheckSameSpots(stream, split);
  for (const char* bad : {" --split-share 1.5", " --split-share -0.1", " --settle-frames 151"}) {
    CAPTURE(bad);
    (void)RunBash(dir, run + bad + " " + kTake + " 2>/dev/null", &status);
    CHECK(status != 0);
  }
}
}  // namespace beckon::test
