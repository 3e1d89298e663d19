// Stream faults at the command line (issue 22, item 5, and its "Output that misleads"): one
// frame off the clock costs that frame, every error is counted and the count said, play's files
// are segments, a silent TCP peer is let go after --idle-s, spotting is identical offline,
// piped and over TCP, and the messages of --robot-out -, --reject-scale with a model, an
// unknown option, an unreadable file. On the fixtures of tests/data/streams (no shared data).
#include <doctest/doctest.h>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_cli.h"
#include "spots.h"
#include "temp_dir.h"

namespace beckon::test {
namespace {

const std::string kCli = BECKON_CLI;
const std::string kFixtures = std::string(BECKON_SOURCE_DIR) + "/tests/data/streams";
const std::string kPush = kFixtures + "/P2_2_3_p05.csv";
const std::string kBeat = kFixtures + "/P2_2_11_p05.csv";
const std::string kTrain = " --train " + kFixtures + " --pretrain-epochs 5";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// What `beckon play --speed 0 --to -` sends for the files.
std::vector<std::string> Played(const TempDir& dir, const std::string& files) {
  int status = -1;
  const std::string wire = RunBash(dir, kCli + " play --speed 0 --to - " + files + " 2>/dev/null", &status);
  REQUIRE(status == 0);
  return Lines(wire);
}

// `spot --json --stream -` over these lines; its stderr in *err.
Spots SpotWire(const TempDir& dir, const std::vector<std::string>& wire, std::string* err, const std::string& options = "") {
  const std::string in = dir.Write("wire.csv", Join(wire));
  const CliResult r = RunCli("spot --json --stream -" + kTrain + options + " < " + in, dir);
  *err = r.err;
  INFO(r.err);
  REQUIRE(r.status == 0);
  return ParseSpots(r.out);
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_CASE("cli: one frame 10 s ahead costs that frame alone (before: 292 good frames and 6 of 10 tags)") {
  const TempDir dir;
  const std::vector<std::string> clean = Played(dir, kPush);
  REQUIRE(clean.size() == 640U);  // the header and 639 frames
  std::string err;
  const Spots base = SpotWire(dir, clean, &err);
  REQUIRE(base.spots.size() >= 5U);
  std::vector<std::string> faulty = clean;
  const std::size_t at = 300;  // line 301
  const std::size_t comma = faulty[at].find(',');
  faulty[at] = std::to_string(std::stoll(faulty[at].substr(0, comma)) + 10000000) + faulty[at].substr(comma);
  // The reference: the take without that frame (the 30 Hz grid interpolates across it).
  std::vector<std::string> without = clean;
  without.erase(without.begin() + static_cast<std::ptrdiff_t>(at));
  const Spots want = SpotWire(dir, without, &err);
  const Spots got = SpotWire(dir, faulty, &err);
  INFO(err);
  const nlohmann::json report = StreamReport(err);
  CHECK(report["frames"] == 638U);  // 639 less the outlier
  CHECK(report["malformed"] == 1U);
  CHECK(report["off_clock_frames"] == 1U);
  CHECK(err.find("malformed: stdin:301: timestamp ") != std::string::npos);
  CHECK(got.summary["tags"] == base.summary["tags"]);
  CHECK(got.summary["f1"] == base.summary["f1"]);
  CHECK(got.spots.size() == base.spots.size());
  CheckSameSpots(got, want);
  CHECK(got.summary["stream"]["malformed"] == 1U);
}

TEST_CASE("cli: every error is counted, and those not printed are said with the count (before: 20 lines, no word of the rest)") {
  const TempDir dir;
  std::vector<std::string> wire;
  std::size_t inserted = 0;
  for (const std::string& line : Played(dir, kPush)) {
    wire.push_back(line);
    if (wire.size() > 1 && wire.size() % 2 == 0 && inserted < 300) {
      wire.push_back("garbage " + std::to_string(inserted++));
    }
  }
  REQUIRE(inserted == 300U);
  std::string err;
  const Spots got = SpotWire(dir, wire, &err);
  INFO(err);
  CHECK(Count(err, "malformed: stdin:") == 20U);
  CHECK(err.find("malformed: ...and 280 more errors not shown (300 in all; the last: stdin:") != std::string::npos);
  CHECK(StreamReport(err)["malformed"] == 300U);
  CHECK(got.summary["stream"]["malformed"] == 300U);
  CHECK(got.summary["stream"]["frames"] == 639U);
}

TEST_CASE("cli: spotting is identical offline, piped and over TCP, and play's files are segments, nothing spotted at the seam") {
  const TempDir dir;
  int status = -1;
  const Spots offline = ParseSpots(RunBash(dir, kCli + " spot --json" + kTrain + " " + kPush + " " + kBeat + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  REQUIRE(offline.spots.size() >= 10U);
  // Piped: the two files as one stream, a header before each (before: one more spot, at the seam).
  std::string err;
  const Spots piped = SpotWire(dir, Played(dir, kPush + " " + kBeat), &err);
  INFO(err);
  CheckSameSpots(piped, offline);
  CHECK(piped.summary["f1"] == offline.summary["f1"]);
  CHECK(piped.summary["precision"] == offline.summary["precision"]);
  CHECK(err.find("stream: line 641: a header again: a new segment") != std::string::npos);
  CHECK(StreamReport(err)["segments"] == 1U);
  // Over TCP: spot listens on a port of its choosing, play connects to it.
  const std::string log = dir.Path("tcp.err");
  const std::string script =
      kCli + " spot --json --connections 1 --stream tcp://127.0.0.1:0" + kTrain + " > " + dir.Path("tcp.out") + " 2>" + log +
      " & spot=$!\n"
      "for i in $(seq 600); do port=$(sed -n 's/^listening on tcp:\\/\\/127.0.0.1://p' " + log +
      "); [ -n \"$port\" ] && break; sleep 0.05; done\n" + kCli + " play --speed 0 --to tcp://127.0.0.1:$port " + kPush + " " +
      kBeat + " 2>/dev/null\nwait $spot";
  (void)RunBash(dir, script, &status);
  INFO(ReadText(log));
  REQUIRE(status == 0);
  const Spots tcp = ParseSpots(ReadText(dir.Path("tcp.out")));
  CheckSameSpots(tcp, offline);
  CHECK(tcp.summary["f1"] == offline.summary["f1"]);
}

TEST_CASE("cli: a TCP peer that connects and sends nothing is let go after --idle-s, and the sensor behind it is spotted") {
  const TempDir dir;
  int status = -1;
  const Spots offline = ParseSpots(RunBash(dir, kCli + " spot --json" + kTrain + " " + kPush + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  const std::string log = dir.Path("tcp.err");
  // The silent peer connects first and holds its connection open until the end; play
  // connects behind it. Without --idle-s spot would wait for the silent one for ever: the
  // `timeout` turns that into a failure.
  const std::string script =
      "timeout 120 " + kCli + " spot --json --connections 2 --idle-s 0.5 --stream tcp://127.0.0.1:0" + kTrain + " > " +
      dir.Path("tcp.out") + " 2>" + log + " & spot=$!\n" +
      "for i in $(seq 600); do port=$(sed -n 's/^listening on tcp:\\/\\/127.0.0.1://p' " + log +
      "); [ -n \"$port\" ] && break; sleep 0.05; done\n"
      "exec 3<>/dev/tcp/127.0.0.1/$port\n" +
      kCli + " play --speed 0 --to tcp://127.0.0.1:$port " + kPush + " 2>/dev/null\nwait $spot; rc=$?; exec 3<&-; exit $rc";
  (void)RunBash(dir, script, &status);
  const std::string err = ReadText(log);
  INFO(err);
  REQUIRE(status == 0);
  CHECK(err.find("stream: disconnected: no line for 0.5 s (--idle-s); the slot is free") != std::string::npos);
  CHECK(Count(err, "stream: connected") == 2U);
  CheckSameSpots(ParseSpots(ReadText(dir.Path("tcp.out"))), offline);
  // --help says what it does and its default.
  const CliResult help = RunCli("spot --help", dir);
  CHECK(help.out.find("--idle-s FLOAT:FLOAT in [0 - 86400]=10\n") != std::string::npos);
  CHECK(help.out.find("a peer that sends no line for this many seconds is disconnected") != std::string::npos);
}

TEST_CASE("cli: --robot-out - beside the spot lines is refused, and --reject-scale with an existing model is said unused") {
  const TempDir dir;
  CliResult r = RunCli("spot" + kTrain + " --robot-out - " + kPush, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--robot-out -: stdout carries the spot lines already") != std::string::npos);
  CHECK(r.out.find("linear_x") == std::string::npos);
  r = RunCli("replay --robot-out - " + kPush, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--robot-out -: stdout carries the decision lines already") != std::string::npos);
  // A model, then the same with --reject-scale: the model's threshold is kept, and that is said.
  const std::string model = dir.Path("spot.bkmi");
  r = RunCli("spot --json --no-learn" + kTrain + " --model " + model + " " + kPush, dir);
  REQUIRE(r.status == 0);
  const Spots first = ParseSpots(r.out);
  r = RunCli("spot --json --no-learn --no-save --reject-scale 0.5 --model " + model + " " + kPush, dir);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("note: " + model + " exists, so nothing is pretrained and these options are not used: --reject-scale 0.5") !=
        std::string::npos);
  CHECK(r.err.find("the model keeps its rejection threshold") != std::string::npos);
  CheckSameSpots(ParseSpots(r.out), first);
  // Without the option, no note.
  r = RunCli("spot --json --no-learn --no-save --model " + model + " " + kPush, dir);
  CHECK(r.err.find("not used") == std::string::npos);
}

TEST_CASE("cli: an unknown option is named (before: spot --threads 2 x.csv said 'File does not exist: 2')") {
  const TempDir dir;
  const CliResult r = RunCli("spot --threads 2 " + kPush, dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("spot has no option --threads") != std::string::npos);
  CHECK(r.err.find("File does not exist") == std::string::npos);
  // A typo still gets its hint.
  const CliResult typo = RunCli("spot --idle 2 " + kPush, dir);
  CHECK(typo.status == 2);
  CHECK(typo.err.find("spot has no option --idle (did you mean --idle-s?)") != std::string::npos);
}

TEST_CASE("cli: spot skips an unreadable file, says so, and still spots the others and prints the summary") {
  const TempDir dir;
  std::vector<std::string> rows = Lines(ReadText(kPush));
  REQUIRE(rows.size() > 300U);
  rows[299] = rows[299].substr(0, rows[299].find(' ')) + " nan" + rows[299].substr(rows[299].find(' ', rows[299].find(' ') + 1));
  const std::string bad = dir.Write("P2_2_3_p99.csv", Join(rows));
  int status = -1;
  const Spots alone = ParseSpots(RunBash(dir, kCli + " spot --json" + kTrain + " " + kBeat + " 2>/dev/null", &status));
  REQUIRE(status == 0);
  const CliResult r = RunCli("spot --json" + kTrain + " " + bad + " " + kBeat, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("skipped: " + bad + ":300: field 2 (HIP_CENTER.x) is not finite: 'nan' (file skipped)") != std::string::npos);
  CHECK(r.err.find("1 of 2 file(s) skipped") != std::string::npos);
  const Spots got = ParseSpots(r.out);
  CheckSameSpots(got, alone);
  CHECK(got.summary["skipped_files"] == 1U);
  CHECK(got.summary["tags"] == alone.summary["tags"]);
  // Nothing readable at all: an error that says so.
  const CliResult none = RunCli("spot" + kTrain + " " + bad, dir);
  CHECK(none.status == 1);
  CHECK(none.err.find("nothing was spotted") != std::string::npos);
}

}  // namespace
}  // namespace beckon::test
