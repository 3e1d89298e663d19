// Recorded joint streams: readers, writer, resampling and windowing (host/streams.h).

#include "formats/streams.h"

#include <doctest/doctest.h>

#include "temp_dir.h"
#include "shared_data.h"
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using beckon::DescriptorFrame;
using beckon::host::CutWindows;
using beckon::host::DetectFormat;
using beckon::host::Joint;
using beckon::host::JointChoice;
using beckon::host::kWindowFrames;
using beckon::host::Point3;
using beckon::host::ReadError;
using beckon::host::ParseRecording;
using beckon::host::ReadRecording;
using beckon::host::Recording;
using beckon::host::Resample;
using beckon::host::StreamFormat;
using beckon::host::Tag;
using beckon::host::TagstreamText;
using beckon::host::TagWindows;
using beckon::host::TakeWindow;
using beckon::host::Track;
using beckon::host::RecordedWindow;
using beckon::host::WindowStatus;

namespace {

const std::string kFixtures = std::string(BECKON_SOURCE_DIR) + "/tests/data/streams";
const std::string kShared = BECKON_SHARED_DATA_DIR;  // all six takes, MSRC-12 (BECKON_NEEDS_SHARED)
// Three of the six kinect2-laban takes in the repository (byte for byte those of ../shared).
const std::string kTakes = std::string(BECKON_SOURCE_DIR) + "/host/data/kinect2-laban";

using beckon::test::TempDir;

// Reading `path` must throw a ReadError at `line` whose reason contains `reason`.
void ExpectReadError(const std::string& path, std::size_t line, const std::string& reason,
                     StreamFormat format = StreamFormat::kAuto) {
  bool thrown = false;
  try {
    (void)ReadRecording(path, format);
  } catch (const ReadError& e) {
    thrown = true;
    INFO("what(): ", std::string(e.what()));
    CHECK(e.file() == path);
    CHECK(e.line() == line);
    CHECK(e.reason().find(reason) != std::string::npos);
    const std::string prefix = line == 0 ? path + ": " : path + ":" + std::to_string(line) + ": ";
    CHECK(std::string(e.what()) == prefix + e.reason());
  }
  CHECK_MESSAGE(thrown, "no ReadError for ", path);
}

// One MSRC-12 row: timestamp, then 20 joints (x y z w); joint j at (j+1)/10, (j+1)/100, 2.
std::string MsrcRow(long long timestamp_us, bool tracked = true) {
  std::string row = std::to_string(timestamp_us);
  for (int j = 0; j < 20; ++j) {
    if (tracked) {
      row += " " + std::to_string((j + 1) / 10.0) + " " + std::to_string((j + 1) / 100.0) + " 2.000000 1.000000";
    } else {
      row += " 0 0 0 0";
    }
  }
  return row;
}

std::string MsrcRows(int count, long long t0 = 1000000, long long step = 33333) {
  std::string out;
  for (int i = 0; i < count; ++i) out += MsrcRow(t0 + i * step) + "\r\n";
  return out;
}

// One Kinect v2 row (timestamp in 100 ns), every joint tracked (state 2), trailing comma.
std::string KinectRow(long long ticks, int state = 2) {
  std::string row = std::to_string(ticks) + ",";
  for (int j = 0; j < 25; ++j) row += "0.1,0.2,2.5," + std::to_string(state) + ",";
  return row;
}

// A synthetic recording of `joints` on `timestamps`; `at(frame, joint)` gives the position,
// and a position of (0,0,0) is untracked (as the readers decide it).
Recording Synthetic(const std::vector<Joint>& joints, const std::vector<std::int64_t>& timestamps,
                    const std::function<Point3(std::size_t, Joint)>& at) {
  Recording rec;
  rec.path = "synthetic";
  rec.format = StreamFormat::kBeckonCsv;
  rec.joints = joints;
  rec.timestamps_us = timestamps;
  for (std::size_t f = 0; f < timestamps.size(); ++f) {
    for (Joint j : joints) {
      const Point3 p = at(f, j);
      rec.positions.push_back(p);
      rec.tracked.push_back(p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F ? 0 : 1);
    }
  }
  return rec;
}

// Timestamps of an exact 30 Hz stream: round(i * 1e6 / 30) µs.
std::vector<std::int64_t> Exact30Hz(std::size_t count, std::int64_t t0 = 0) {
  std::vector<std::int64_t> ts;
  for (std::size_t i = 0; i < count; ++i)
    ts.push_back(t0 + static_cast<std::int64_t>(std::llround(static_cast<double>(i) * 1e6 / 30.0)));
  return ts;
}

// x ramps 0.1 m per second from 1 m; y and z are constant.
Point3 Ramp(double seconds) { return {static_cast<float>(1.0 + 0.1 * seconds), 0.5F, 2.0F}; }

Tag TagAt(std::int64_t timestamp_us, std::size_t line) {
  Tag tag;
  tag.timestamp_us = timestamp_us;
  tag.gesture = "wave";
  tag.line = line;
  return tag;
}

}  // namespace

// --- readers on real data ---------------------------------------------------------------------

TEST_CASE("streams: MSRC-12 fixture P2_2_3_p05 reads every frame, number and tag") {
  const std::string path = kFixtures + "/P2_2_3_p05.csv";
  CHECK(DetectFormat(path) == StreamFormat::kMsrc12);
  const Recording rec = ReadRecording(path);
  CHECK(rec.format == StreamFormat::kMsrc12);
  CHECK(rec.warnings.empty());
  CHECK(rec.frame_count() == 639);
  REQUIRE(rec.joint_count() == 20);
  CHECK(rec.joints[11] == Joint::kHandRight);
  CHECK(rec.timestamps_us.front() == 16229860217);
  CHECK(rec.timestamps_us.back() == 16251545885);
  // Line 30: "16230837536 0.072502 0.128441 2.979619 1.000000 0.068870 ..."
  CHECK(rec.timestamps_us[29] == 16230837536);
  CHECK(rec.position(29, 0)[0] == 0.072502F);
  CHECK(rec.position(29, 0)[1] == 0.128441F);
  CHECK(rec.position(29, 0)[2] == 2.979619F);
  CHECK(rec.position(29, 1)[0] == 0.068870F);
  CHECK(rec.is_tracked(29, 11));
  // The file starts with 21 all-zero (no skeleton) frames.
  CHECK_FALSE(rec.is_tracked(0, 11));
  CHECK_FALSE(rec.is_tracked(20, 0));
  CHECK(rec.is_tracked(21, 0));

  REQUIRE(rec.tags.size() == 10);
  CHECK(rec.tags_path == kFixtures + "/P2_2_3_p05.tagstream");
  // "809617484361;G3  Push right": (809617484361 * 1000 + 24937) / 49875 = 16232932017
  // (809617484385937 = 49875 * 16232932017 + 38062).
  CHECK(rec.tags[0].timestamp_us == 16232932017);
  CHECK(rec.tags[0].gesture == "Push right");
  CHECK(rec.tags[0].msrc_gesture_id == 3);
  CHECK(rec.tags[0].line == 2);
  CHECK(rec.tags[9].line == 11);
}

TEST_CASE("streams: MSRC-12 fixture P2_2_11_p05 reads one-space gesture names") {
  const Recording rec = ReadRecording(kFixtures + "/P2_2_11_p05.csv");
  CHECK(rec.warnings.empty());
  CHECK(rec.frame_count() == 768);
  REQUIRE(rec.tags.size() == 10);
  CHECK(rec.tags[0].gesture == "Beat both");
  CHECK(rec.tags[0].msrc_gesture_id == 11);
  // 870539065345 -> (870539065345000 + 24937) / 49875
  CHECK(rec.tags[0].timestamp_us == 17454417350);
}

TEST_CASE("streams: kinect2-laban Ges04_comehere has 25 joints and 172 frames") {
  const std::string path = kTakes + "/Ges04_comehere.csv";
  CHECK(DetectFormat(path) == StreamFormat::kKinect2);
  const Recording rec = ReadRecording(path);
  CHECK(rec.format == StreamFormat::kKinect2);
  CHECK(rec.warnings.empty());
  CHECK(rec.joint_count() == 25);
  CHECK(rec.frame_count() == 172);
  CHECK(rec.joints[24] == Joint::kThumbRight);
  CHECK(rec.tags.empty());
  // 95833559566 x 100 ns = 9583355956.6 us, rounded to nearest.
  CHECK(rec.timestamps_us.front() == 9583355957);
  // First row: SpineBase (-0.0491691, -0.34826, 2.72472, 2).
  CHECK(rec.position(0, 0)[0] == -0.0491691F);
  CHECK(rec.position(0, 0)[2] == 2.72472F);
  CHECK(rec.is_tracked(0, 0));
}

TEST_CASE("streams: every kinect2-laban take reads, including one without a final newline") {
  BECKON_NEEDS_SHARED("kinect2-laban");
  const std::map<std::string, std::size_t> frames = {{"Ges01_wavehand", 154},  {"Ges02_balancinghands", 161},
                                                     {"Ges03_drawlines", 213}, {"Ges04_comehere", 172},
                                                     {"Ges05_demopoint", 190}, {"Ges06_chickenwing", 160}};
  for (const auto& [name, count] : frames) {
    INFO(name);
    const Recording rec = ReadRecording(kShared + "/kinect2-laban/" + name + ".csv");
    CHECK(rec.frame_count() == count);
    CHECK(rec.warnings.empty());
  }
}

// --- detection --------------------------------------------------------------------------------

TEST_CASE("streams: format detection reads the content, not the file name, and an override forces a reader") {
  const TempDir dir;
  const std::string msrc = dir.Write("looks-like-beckon.csv", MsrcRows(3));
  const std::string kinect = dir.Write("P1_1_3_p01.csv", KinectRow(10000000) + "\n" + KinectRow(10333333) + "\n");
  const std::string beckon =
      dir.Write("take.tagstream", "timestamp_us,HAND_RIGHT.x,HAND_RIGHT.y,HAND_RIGHT.z\n0,1,2,3\n");
  const std::string bom = dir.Write("bom.txt", "\xEF\xBB\xBFtimestamp_us,HEAD.x,HEAD.y,HEAD.z\n0,1,2,3\n");
  CHECK(DetectFormat(msrc) == StreamFormat::kMsrc12);
  CHECK(DetectFormat(kinect) == StreamFormat::kKinect2);
  CHECK(DetectFormat(beckon) == StreamFormat::kBeckonCsv);
  CHECK(DetectFormat(bom) == StreamFormat::kBeckonCsv);
  CHECK(ReadRecording(kinect).frame_count() == 2);
  CHECK(ReadRecording(beckon).joints == std::vector<Joint>{Joint::kHandRight});

  // Forcing a reader skips detection: a Kinect v2 file read as MSRC-12 fails on line 1.
  ExpectReadError(kinect, 1, "expected 81 space separated numbers", StreamFormat::kMsrc12);
  ExpectReadError(msrc, 1, "the header must start with timestamp_us", StreamFormat::kBeckonCsv);
  CHECK(ReadRecording(msrc, StreamFormat::kMsrc12).frame_count() == 3);

  CHECK(beckon::host::ParseStreamFormat("MSRC12") == StreamFormat::kMsrc12);
  CHECK(beckon::host::ParseStreamFormat("beckon") == StreamFormat::kBeckonCsv);
  CHECK(beckon::host::ParseStreamFormat(beckon::host::StreamFormatName(StreamFormat::kKinect2)) ==
        StreamFormat::kKinect2);
  CHECK_FALSE(beckon::host::ParseStreamFormat("xml"));
}

// --- errors -----------------------------------------------------------------------------------

TEST_CASE("streams: errors name the file, the line and the reason") {
  const TempDir dir;

  SUBCASE("a file that cannot be opened") {
    ExpectReadError(dir.Path("missing.csv"), 0, "cannot open");
    ExpectReadError(dir.Path(""), 0, "is a directory");
  }
  SUBCASE("an empty file, or one of blank lines") {
    ExpectReadError(dir.Write("empty.csv", ""), 0, "file is empty");
    ExpectReadError(dir.Write("blank.csv", "\r\n  \r\n"), 0, "only blank lines");
    ExpectReadError(dir.Write("header-only.csv", "timestamp_us,HEAD.x,HEAD.y,HEAD.z\n"), 1, "no frames");
  }
  SUBCASE("unknown format") {
    ExpectReadError(dir.Write("prose.csv", "\nhello world\n"), 2, "unknown format");
    ExpectReadError(dir.Write("one-number.csv", "42\n"), 1, "unknown format");
  }
  SUBCASE("garbage bytes") {
    std::string bytes = MsrcRows(2);
    bytes += std::string(
        "\x7F"
        "ELF\x02\x01\x01\x00\x00",
        9);
    ExpectReadError(dir.Write("binary.csv", bytes), 3, "binary data: control byte 0x7F at column 1");
    ExpectReadError(dir.Write("utf16.csv", std::string("\xFF\xFEt\0i\0", 6)), 1, "UTF-16 text");
    ExpectReadError(dir.Write("nul.csv", std::string("1 2\0 3\n", 7)), 1, "control byte 0x00 at column 4");
  }
  SUBCASE("wrong field count") {
    std::string rows = MsrcRows(2);
    rows += MsrcRow(2000000).substr(0, MsrcRow(2000000).rfind(' ')) + "\r\n";  // 80 numbers
    ExpectReadError(dir.Write("short.csv", rows), 3,
                    "expected 81 space separated numbers (timestamp, then 20 joints x (x y z w)), found 80");
    ExpectReadError(
        dir.Write("k2.csv", KinectRow(1) + "\n" + KinectRow(400000) + "0,\n"), 2,
        "expected 101 comma separated values (timestamp, then 25 joints x (X,Y,Z,TrackingState)), found 102");
  }
  SUBCASE("non-numeric field") {
    std::string row = MsrcRow(1100000);
    row.replace(row.find(' ') + 1, 8, "abc");  // HIP_CENTER.x
    ExpectReadError(dir.Write("abc.csv", MsrcRows(1) + row + "\r\n"), 2,
                    "field 2 (HIP_CENTER.x) is not a number: 'abc'");
    ExpectReadError(dir.Write("ts.csv", "12.5" + MsrcRow(0).substr(1) + "\r\n"), 1,
                    "field 1 (timestamp_us) is not an integer: '12.5'");
  }
  SUBCASE("non-finite value") {
    for (const std::string bad : {"nan", "inf", "-inf", "NaN", "infinity"}) {
      INFO(bad);
      std::string row = MsrcRow(1100000);
      const std::size_t y = row.find(' ', row.find(' ') + 1) + 1;  // HIP_CENTER.y
      row.replace(y, row.find(' ', y) - y, bad);
      ExpectReadError(dir.Write("nan.csv", MsrcRows(1) + row + "\r\n"), 2,
                      "field 3 (HIP_CENTER.y) is not finite: '" + bad + "'");
    }
    ExpectReadError(dir.Write("big.csv", "timestamp_us,HEAD.x,HEAD.y,HEAD.z\n0,1,2,1e39\n"), 2,
                    "field 4 (HEAD.z) is out of range: '1e39'");
  }
  SUBCASE("timestamps going backwards, or repeating") {
    const std::string back = MsrcRow(1000000) + "\r\n" + MsrcRow(1033333) + "\r\n" + MsrcRow(1020000) + "\r\n";
    ExpectReadError(dir.Write("back.csv", back), 3, "timestamp goes backwards: 1020000 us after 1033333 us on line 2");
    const std::string dup = MsrcRow(1000000) + "\r\n" + MsrcRow(1033333) + "\r\n" + MsrcRow(1033333) + "\r\n";
    ExpectReadError(dir.Write("dup.csv", dup), 3, "duplicate timestamp 1033333 us (line 2 has it too)");
    ExpectReadError(dir.Write("dup.txt", "timestamp_us,HEAD.x,HEAD.y,HEAD.z\n5,1,1,1\n\n5,1,1,1\n"), 4,
                    "duplicate timestamp 5 us");
  }
  SUBCASE("a tag outside the recording's time span") {
    // Frames span 1000000..1066666 us; tick 49875 * 1100 = 1100 ms = 1100000 us.
    const std::string csv = dir.Write("late.csv", MsrcRows(3));
    dir.Write("late.tagstream", "XQPCTick;Tag\r\n" + std::to_string(49875 * 1000LL) + ";G3  Push right\r\n" +
                                    std::to_string(49875 * 1100LL) + ";G3  Push right\r\n");
    bool thrown = false;
    try {
      (void)ReadRecording(csv);
    } catch (const ReadError& e) {
      thrown = true;
      CHECK(e.file() == dir.Path("late.tagstream"));
      CHECK(e.line() == 3);
      CHECK(e.reason().find(
                "tag at 1100000 us (tick 54862500) lies outside the recording's time span [1000000, 1066666] us") == 0);
    }
    CHECK(thrown);
  }
  SUBCASE("Kinect v2 tracking state") {
    ExpectReadError(dir.Write("neg.csv", KinectRow(-7) + "\n"), 1,
                    "field 1 (timestamp, 100 ns units) is negative: '-7'");
    ExpectReadError(dir.Write("state.csv", KinectRow(1) + "\n" + KinectRow(400000, 3) + "\n"), 2,
                    "field 5 (HIP_CENTER.TrackingState) must be 0, 1 or 2: '3'");
  }
  SUBCASE("beckon CSV header and rows") {
    const std::string head = "timestamp_us,HAND_LEFT.x,HAND_LEFT.y,HAND_LEFT.z";
    ExpectReadError(dir.Write("h1.csv", "timestamp_us,HAND_LEFT.x,HAND_LEFT.y\n0,1,2\n"), 1, "found 2 joint columns");
    ExpectReadError(dir.Write("h2.csv", "timestamp_us,PINKY.x,PINKY.y,PINKY.z\n0,1,2,3\n"), 1,
                    "column 2 'PINKY.x': unknown joint 'PINKY'");
    ExpectReadError(dir.Write("h3.csv", "timestamp_us,HAND_LEFT.x,HAND_LEFT.z,HAND_LEFT.y\n0,1,2,3\n"), 1,
                    "column 3: expected HAND_LEFT.y, found 'HAND_LEFT.z'");
    ExpectReadError(dir.Write("h4.csv", head + ",HAND_LEFT.x,HAND_LEFT.y,HAND_LEFT.z\n0,1,2,3,1,2,3\n"), 1,
                    "joint HAND_LEFT appears twice");
    ExpectReadError(dir.Write("h5.csv", "timestamp_us,gesture,HEAD.x,HEAD.y\n0,,1,2\n"), 1,
                    "gesture must be the last column");
    ExpectReadError(dir.Write("h6.csv", head + ",\n0,1,2,3,\n"), 1, "column 5 has no name");
    ExpectReadError(dir.Write("r1.csv", head + ",gesture\n0,1,2,3,\n1,1,2,3\n"), 3,
                    "expected 5 comma separated fields as in the header (line 1), found 4");
    ExpectReadError(dir.Write("r2.csv", head + "\n0,1,,3\n"), 2, "field 3 (HAND_LEFT.y) is empty");
  }
}

TEST_CASE("streams: the memory reader gives what the file reader gives, and names its text in errors") {
  const auto slurp = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string path = kFixtures + "/P2_2_3_p05.csv";
  const std::string csv = slurp(path);
  const std::string tags = slurp(kFixtures + "/P2_2_3_p05.tagstream");
  REQUIRE_FALSE(csv.empty());
  const Recording file = ReadRecording(path);
  const Recording memory =
      ParseRecording("upload.csv", csv, StreamFormat::kAuto, TagstreamText{"upload.tagstream", tags});
  CHECK(memory.path == "upload.csv");
  CHECK(memory.format == StreamFormat::kMsrc12);
  CHECK(memory.warnings.empty());
  CHECK(memory.timestamps_us == file.timestamps_us);
  CHECK(memory.positions == file.positions);
  CHECK(memory.tracked == file.tracked);
  REQUIRE(memory.tags.size() == file.tags.size());
  for (std::size_t i = 0; i < file.tags.size(); ++i) {
    CHECK(memory.tags[i].timestamp_us == file.tags[i].timestamp_us);
    CHECK(memory.tags[i].gesture == file.tags[i].gesture);
    CHECK(memory.tags[i].line == file.tags[i].line);
  }
  CHECK(memory.tags_path == "upload.tagstream");
  // Without a tagstream: no tags, and a warning that says why (no file is looked for).
  const Recording untagged = ParseRecording(path, csv, StreamFormat::kMsrc12);
  CHECK(untagged.tags.empty());
  REQUIRE(untagged.warnings.size() == 1);
  CHECK(untagged.warnings[0].reason.find("no tagstream given") != std::string::npos);

  const auto expect = [](const std::string& text, std::size_t line, const std::string& reason) {
    bool thrown = false;
    try {
      (void)ParseRecording("mem.csv", text, StreamFormat::kAuto);
    } catch (const ReadError& e) {
      thrown = true;
      INFO("what(): ", std::string(e.what()));
      CHECK(e.file() == "mem.csv");
      CHECK(e.line() == line);
      CHECK(e.reason().find(reason) != std::string::npos);
      CHECK(std::string(e.what()) == (line == 0 ? "mem.csv: " : "mem.csv:" + std::to_string(line) + ": ") + e.reason());
    }
    CHECK(thrown);
  };
  expect("", 0, "file is empty");
  expect(std::string("\xFF\xFEt\0i\0", 6), 1, "UTF-16 text");
  expect(MsrcRows(2) + "\x7F" "ELF", 3, "binary data: control byte 0x7F at column 1");
  expect("timestamp_us,HEAD.x,HEAD.y,HEAD.z\n", 1, "no frames");
}

TEST_CASE("streams: CRLF, LF and lone CR line ends read the same") {
  const TempDir dir;
  const std::string lf = "timestamp_us,HEAD.x,HEAD.y,HEAD.z,gesture\n0,1,2,3,\n33333,1,2,4,wave\n66667,1,2,5,\n";
  std::string crlf;
  std::string cr;
  for (char c : lf) {
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    cr += c == '\n' ? '\r' : c;
  }
  std::string mixed = "timestamp_us,HEAD.x,HEAD.y,HEAD.z,gesture\r\n0,1,2,3,\n33333,1,2,4,wave\r66667,1,2,5,";
  std::vector<Recording> recs;
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"lf.csv", lf}, {"crlf.csv", crlf}, {"cr.csv", cr}, {"mixed.csv", mixed}}) {
    recs.push_back(ReadRecording(dir.Write(name, text)));
  }
  for (const Recording& rec : recs) {
    INFO(rec.path);
    CHECK(rec.timestamps_us == recs[0].timestamps_us);
    CHECK(rec.positions == recs[0].positions);
    REQUIRE(rec.tags.size() == 1);
    CHECK(rec.tags[0].line == 3);
    CHECK(rec.tags[0].timestamp_us == 33333);
  }
  CHECK(recs[0].warnings.empty());
  CHECK(recs[1].warnings.empty());
  CHECK(recs[2].warnings.empty());
  REQUIRE(recs[3].warnings.size() == 1);
  CHECK(recs[3].warnings[0].ToString() ==
        dir.Path("mixed.csv") + ":2: mixed line ends (CRLF before, LF here); every CRLF, LF and lone CR ends one line");
}

TEST_CASE("streams: irregular tagstreams are read where possible, and every skip is a warning") {
  const TempDir dir;
  const std::string csv = dir.Write("P9_9_3_p99.csv", MsrcRows(200));  // 1 s .. 7.63 s
  const auto tick = [](long long usec) { return std::to_string(usec * 49875 / 1000); };

  SUBCASE("missing tagstream") {
    const Recording rec = ReadRecording(csv);
    CHECK(rec.tags.empty());
    REQUIRE(rec.warnings.size() == 1);
    CHECK(rec.warnings[0].line == 0);
    CHECK(rec.warnings[0].reason.find("no tagstream beside it") == 0);
  }
  SUBCASE("odd lines") {
    dir.Write("P9_9_3_p99.tagstream",
              "XQPCTick;Tag\n" + tick(2000000) + ";G3  Push right\n" +  // line 2: fine
                  tick(3000000) + ";G3 Push right  \n" +                // line 3: one space, trailing blanks
                  "\n" +                                                // line 4: blank
                  "garbage without separator\n" +                       // line 5
                  "12x;G3  Push right\n" +                              // line 6: bad tick
                  tick(4000000) + ";\n" +                               // line 7: no gesture
                  tick(5000000) + ";Shoot\n" +                          // line 8: no G<id>
                  tick(6000000) + ";G6\tShoot");                        // line 9: tab, no final newline
    const Recording rec = ReadRecording(csv);
    REQUIRE(rec.tags.size() == 4);
    CHECK(rec.tags[0].line == 2);
    CHECK(rec.tags[1].gesture == "Push right");
    CHECK(rec.tags[1].msrc_gesture_id == 3);
    CHECK(rec.tags[2].gesture == "Shoot");
    CHECK_FALSE(rec.tags[2].msrc_gesture_id);
    CHECK(rec.tags[3].msrc_gesture_id == 6);
    CHECK(rec.tags[3].line == 9);
    std::vector<std::size_t> lines;
    for (const auto& w : rec.warnings) lines.push_back(w.line);
    CHECK(lines == std::vector<std::size_t>{4, 5, 6, 7});
    CHECK(rec.warnings[1].ToString() ==
          dir.Path("P9_9_3_p99.tagstream") +
              ":5: tag line skipped: no ';' between tick and tag: 'garbage without separator'");
    CHECK(rec.warnings[2].reason == "tag line skipped: tick is not a non-negative integer: '12x'");
  }
  SUBCASE("missing header") {
    dir.Write("P9_9_3_p99.tagstream", tick(2000000) + ";G3  Push right\r\n");
    const Recording rec = ReadRecording(csv);
    CHECK(rec.tags.size() == 1);
    REQUIRE(rec.warnings.size() == 1);
    CHECK(rec.warnings[0].reason.find("header XQPCTick;Tag missing") == 0);
  }
}

// --- beckon CSV writer ------------------------------------------------------------------------

TEST_CASE("streams: beckon CSV round trip (write, then read)") {
  const TempDir dir;
  SUBCASE("synthetic, with untracked joints and labelled tags") {
    Recording rec = Synthetic({Joint::kHandLeft, Joint::kHead, Joint::kThumbRight}, {-5, 0, 33333, 66667, 100000},
                              [](std::size_t f, Joint j) -> Point3 {
                                if (f == 2 && j == Joint::kHead) return {0.0F, 0.0F, 0.0F};
                                // Within the 20 m a reader accepts (kMaxPlausibleMetres).
                                return {0.1F * static_cast<float>(f), -1.0F / 3.0F, 2.0F + 0.5F * static_cast<float>(j)};
                              });
    rec.tags.push_back(TagAt(33333, 0));
    rec.tags.back().gesture = "come here";
    rec.tags.push_back(TagAt(100000, 0));
    rec.tags.back().gesture = "Push right";
    rec.tags.back().msrc_gesture_id = 3;
    const std::string path = dir.Path("out.csv");
    beckon::host::WriteBeckonCsv(rec, path);
    const Recording back = ReadRecording(path);
    CHECK(back.format == StreamFormat::kBeckonCsv);
    CHECK(back.warnings.empty());
    CHECK(back.joints == rec.joints);
    CHECK(back.timestamps_us == rec.timestamps_us);
    CHECK(back.positions == rec.positions);  // shortest round-trip float text: bit exact
    CHECK(back.tracked == rec.tracked);
    REQUIRE(back.tags.size() == 2);
    CHECK(back.tags[0].gesture == "come here");
    CHECK_FALSE(back.tags[0].msrc_gesture_id);
    CHECK(back.tags[0].line == 4);
    CHECK(back.tags[1].gesture == "Push right");
    CHECK(back.tags[1].msrc_gesture_id == 3);
    CHECK(back.tags[1].timestamp_us == 100000);
    CHECK(back.tags_path == path);
  }
  SUBCASE("the MSRC-12 fixture: tags move to their nearest frame") {
    const Recording rec = ReadRecording(kFixtures + "/P2_2_3_p05.csv");
    const std::string path = dir.Path("msrc.csv");
    beckon::host::WriteBeckonCsv(rec, path);
    const Recording back = ReadRecording(path);
    CHECK(back.joints == rec.joints);
    CHECK(back.timestamps_us == rec.timestamps_us);
    CHECK(back.positions == rec.positions);  // untracked MSRC joints are (0,0,0) already
    CHECK(back.tracked == rec.tracked);
    REQUIRE(back.tags.size() == rec.tags.size());
    for (std::size_t i = 0; i < rec.tags.size(); ++i) {
      const auto& ts = rec.timestamps_us;
      const auto nearest = *std::min_element(ts.begin(), ts.end(), [&](std::int64_t a, std::int64_t b) {
        return std::llabs(a - rec.tags[i].timestamp_us) < std::llabs(b - rec.tags[i].timestamp_us);
      });
      CHECK(back.tags[i].timestamp_us == nearest);
      CHECK(back.tags[i].gesture == rec.tags[i].gesture);
      CHECK(back.tags[i].msrc_gesture_id == rec.tags[i].msrc_gesture_id);
    }
  }
  SUBCASE("what the format cannot hold is refused") {
    Recording rec = Synthetic({Joint::kHead}, {0, 10, 20}, [](std::size_t, Joint) { return Point3{1.0F, 1.0F, 1.0F}; });
    rec.tags = {TagAt(0, 0), TagAt(2, 0)};
    CHECK_THROWS_AS(beckon::host::WriteBeckonCsv(rec, dir.Path("x.csv")), std::invalid_argument);
    rec.tags = {TagAt(0, 0)};
    rec.tags[0].gesture = "a,b";
    CHECK_THROWS_AS(beckon::host::WriteBeckonCsv(rec, dir.Path("x.csv")), std::invalid_argument);
    rec.tags[0].gesture = " padded";
    CHECK_THROWS_AS(beckon::host::WriteBeckonCsv(rec, dir.Path("x.csv")), std::invalid_argument);
    CHECK_THROWS_AS(beckon::host::WriteBeckonCsv(Recording{}, dir.Path("x.csv")), std::invalid_argument);
    Recording twice = rec;
    twice.tags.clear();
    twice.joints = {Joint::kHead, Joint::kHead};
    twice.positions.resize(6, Point3{1.0F, 1.0F, 1.0F});
    twice.tracked.resize(6, 1);
    CHECK_THROWS_WITH_AS(beckon::host::WriteBeckonCsv(twice, dir.Path("x.csv")), doctest::Contains("appears twice"),
                         std::invalid_argument);
    twice.joints = {Joint::kHead};
    CHECK_FALSE(twice.IsConsistent());
    CHECK_THROWS_AS(beckon::host::WriteBeckonCsv(twice, dir.Path("x.csv")), std::invalid_argument);
    CHECK_THROWS_AS(Resample(twice, Joint::kHead), std::invalid_argument);
    rec.tags.clear();
    CHECK_THROWS_AS(beckon::host::WriteBeckonCsv(rec, dir.Path("no-such-dir/x.csv")), std::runtime_error);
  }
}

// --- joints -----------------------------------------------------------------------------------

TEST_CASE("streams: joint names and JointChoice parse in any spelling") {
  CHECK(beckon::host::JointName(Joint::kHandTipRight) == "HAND_TIP_RIGHT");
  for (const char* text : {"HandLeft", "hand_left", "HAND_LEFT", "handleft", " Hand-Left "}) {
    INFO(text);
    CHECK(beckon::host::ParseJoint(text) == Joint::kHandLeft);
    const JointChoice choice = JointChoice::Parse(text);
    CHECK_FALSE(choice.is_active_hand());
    CHECK(choice.joint() == Joint::kHandLeft);
  }
  for (const char* text : {"active-hand", "ACTIVE_HAND", "ActiveHand"}) {
    CHECK(JointChoice::Parse(text).is_active_hand());
  }
  CHECK(JointChoice::Parse("active-hand") == JointChoice::ActiveHand());
  CHECK(JointChoice::Parse("SpineShoulder").joint() == Joint::kSpineShoulder);
  CHECK(JointChoice::Parse(JointChoice::Named(Joint::kFootRight).ToString()) == JointChoice::Named(Joint::kFootRight));
  CHECK_FALSE(beckon::host::ParseJoint("hand"));
  CHECK_FALSE(beckon::host::ParseJoint(""));
  CHECK_THROWS_WITH_AS(JointChoice::Parse("left paw"), doctest::Contains("unknown joint 'left paw'"),
                       std::invalid_argument);
}

// --- resampling -------------------------------------------------------------------------------

TEST_CASE("streams: resampling a linear ramp at irregular timestamps is exact") {
  std::vector<std::int64_t> ts;
  std::int64_t t = 5000000;
  for (int i = 0; i < 120; ++i) {
    ts.push_back(t);
    t += 25000 + (i * 7919) % 30001;  // 25..55 ms steps, like a stream that drops frames
  }
  const Recording rec = Synthetic(
      {Joint::kHandRight}, ts, [&](std::size_t f, Joint) { return Ramp(static_cast<double>(ts[f] - ts[0]) * 1e-6); });
  const Track track = Resample(rec, Joint::kHandRight);
  CHECK(track.t0_us == ts.front());
  CHECK(track.period_us() == doctest::Approx(33333.3333));
  const auto expected_n = static_cast<std::size_t>((ts.back() - ts.front()) * 30 / 1000000 + 1);
  REQUIRE(track.size() == expected_n);
  for (std::size_t k = 0; k < track.size(); ++k) {
    INFO("frame ", k);
    REQUIRE(track.valid[k] == 1);
    const Point3 want = Ramp(static_cast<double>(k) / 30.0);
    CHECK(track.positions[k][0] == doctest::Approx(want[0]).epsilon(1e-6));
    CHECK(track.positions[k][1] == 0.5F);
    CHECK(track.positions[k][2] == 2.0F);
  }
  CHECK(track.NearestFrame(ts.front()) == 0U);
  CHECK(track.NearestFrame(ts.front() + 16666) == 0U);
  CHECK(track.NearestFrame(ts.front() + 16667) == 1U);
  CHECK_FALSE(track.NearestFrame(ts.front() - 16667));
  // The last recorded frame lies less than a period after the last resampled frame.
  CHECK(track.end_us == ts.back());
  CHECK(track.NearestFrame(ts.back()) == track.size() - 1);
  CHECK(track.NearestFrame(ts.back() + 16666) == track.size() - 1);
  CHECK_FALSE(track.NearestFrame(ts.back() + 16667));
}

TEST_CASE("streams: a gap of 5 frames is interpolated, a gap of 6 is invalid") {
  const std::vector<std::int64_t> ts = Exact30Hz(40);
  for (const std::size_t gap : {5U, 6U}) {
    INFO("gap ", gap);
    const Recording rec = Synthetic({Joint::kHandRight}, ts, [&](std::size_t f, Joint) -> Point3 {
      if (f >= 10 && f < 10 + gap) return {0.0F, 0.0F, 0.0F};  // untracked
      return Ramp(static_cast<double>(f) / 30.0);
    });
    const Track track = Resample(rec, Joint::kHandRight);
    REQUIRE(track.size() == 40);
    for (std::size_t k = 0; k < track.size(); ++k) {
      INFO("frame ", k);
      const bool in_gap = k >= 10 && k < 10 + gap;
      if (gap == 6 && in_gap) {
        CHECK(track.valid[k] == 0);
      } else {
        REQUIRE(track.valid[k] == 1);
        CHECK(track.positions[k][0] == doctest::Approx(Ramp(static_cast<double>(k) / 30.0)[0]).epsilon(1e-5));
      }
    }
  }
}

TEST_CASE("streams: the time base spans the tracked skeleton, and edges without the joint are invalid") {
  // Frames 0..9 have no skeleton; frames 10..14 see HEAD but not HAND_RIGHT.
  const std::vector<std::int64_t> ts = Exact30Hz(60, 1000);
  const Recording rec = Synthetic({Joint::kHead, Joint::kHandRight}, ts, [](std::size_t f, Joint j) -> Point3 {
    if (f < 10 || (j == Joint::kHandRight && f < 15)) return {0.0F, 0.0F, 0.0F};
    return {1.0F, 1.0F, 1.0F};
  });
  const Track hand = Resample(rec, Joint::kHandRight);
  CHECK(hand.t0_us == ts[10]);
  REQUIRE(hand.size() == 50);
  for (std::size_t k = 0; k < 5; ++k) CHECK(hand.valid[k] == 0);
  for (std::size_t k = 5; k < 50; ++k) CHECK(hand.valid[k] == 1);
  CHECK_THROWS_AS(Resample(rec, Joint::kFootLeft), std::invalid_argument);
  const Recording day = Synthetic({Joint::kHead}, {0, 25LL * 3600 * 1000000}, [](std::size_t, Joint) {
    return Point3{1.0F, 1.0F, 1.0F};
  });
  CHECK_THROWS_WITH_AS(Resample(day, Joint::kHead), doctest::Contains("resampling is limited to 24 h"),
                       std::invalid_argument);
  CHECK(TakeWindow(day, JointChoice::Named(Joint::kHead)).status == WindowStatus::kNoJoint);
  const Recording none = Synthetic({Joint::kHead}, ts, [](std::size_t, Joint) { return Point3{0.0F, 0.0F, 0.0F}; });
  CHECK(Resample(none, Joint::kHead).size() == 0);
}

// --- windowing --------------------------------------------------------------------------------

TEST_CASE("streams: tag windows are centred, shifted inward at both ends, and rejected with a reason") {
  const std::size_t n = 300;
  const std::vector<std::int64_t> ts = Exact30Hz(n, 7000000);
  Recording rec = Synthetic({Joint::kHandRight}, ts, [](std::size_t f, Joint) -> Point3 {
    if (f >= 200 && f < 210) return {0.0F, 0.0F, 0.0F};  // a 10-frame gap
    return Ramp(static_cast<double>(f) / 30.0);
  });
  rec.path = "take.csv";
  rec.tags_path = "take.csv";
  rec.tags = {TagAt(ts[120], 122), TagAt(ts[20], 22), TagAt(ts[290], 292), TagAt(ts[180], 182)};
  const std::vector<RecordedWindow> windows = TagWindows(rec, JointChoice::Named(Joint::kHandRight));
  REQUIRE(windows.size() == 4);

  const Track track = Resample(rec, Joint::kHandRight);
  const auto same_frames = [&](const RecordedWindow& w, std::size_t first) {
    REQUIRE(w.frames.size() == kWindowFrames);
    for (std::size_t i = 0; i < kWindowFrames; ++i) REQUIRE(w.frames[i] == track.positions[first + i]);
  };
  // Centred: the tag's frame is window frame 75.
  CHECK(windows[0].accepted());
  CHECK(windows[0].first_frame == 45);
  same_frames(windows[0], 45);
  CHECK(windows[0].centre_s == doctest::Approx(4.0));
  CHECK(windows[0].reason == "tag frame 120 at window frame 75");
  // Near the start: shifted inward to frame 0.
  CHECK(windows[1].accepted());
  CHECK(windows[1].first_frame == 0);
  CHECK(windows[1].reason == "tag frame 20 at window frame 20 (shifted inward)");
  same_frames(windows[1], 0);
  // Near the end: shifted inward to the last full window, which holds the gap -> rejected.
  CHECK(windows[2].status == WindowStatus::kGap);
  CHECK(windows[2].frames.empty());
  CHECK(
      windows[2].reason ==
      "HAND_RIGHT is untracked for longer than 5 frames inside the window (window frames 50..59, 6.667 s to 6.967 s)");
  CHECK(windows[2].Describe() == "take.csv:292: tag \"wave\" at 9.667 s: rejected (gap): " + windows[2].reason);
  CHECK(windows[3].status == WindowStatus::kGap);

  // Without the gap the end window is shifted inward.
  Recording whole =
      Synthetic({Joint::kHandRight}, ts, [](std::size_t f, Joint) { return Ramp(static_cast<double>(f) / 30.0); });
  whole.tags = {TagAt(ts[290], 1)};
  const std::vector<RecordedWindow> end = TagWindows(whole, JointChoice::Named(Joint::kHandRight));
  REQUIRE(end.size() == 1);
  CHECK(end[0].accepted());
  CHECK(end[0].first_frame == n - kWindowFrames);
  CHECK(end[0].reason == "tag frame 290 at window frame 140 (shifted inward)");
}

TEST_CASE("streams: windows are rejected for a short track, a tag outside it, or a missing joint") {
  const std::vector<std::int64_t> ts = Exact30Hz(149);
  Recording rec = Synthetic({Joint::kHandRight}, ts, [](std::size_t, Joint) { return Point3{1.0F, 1.0F, 1.0F}; });
  rec.tags = {TagAt(ts[70], 3)};
  std::vector<RecordedWindow> windows = TagWindows(rec, JointChoice::Named(Joint::kHandRight));
  REQUIRE(windows.size() == 1);
  CHECK(windows[0].status == WindowStatus::kTrackTooShort);
  CHECK(windows[0].reason ==
        "the tracked part of the recording resamples to 149 frames at 30 Hz, fewer than the 150 a window needs");
  CHECK(TakeWindow(rec, JointChoice::Named(Joint::kHandRight)).status == WindowStatus::kTrackTooShort);

  windows = TagWindows(rec, JointChoice::Named(Joint::kHandLeft));
  REQUIRE(windows.size() == 1);
  CHECK(windows[0].status == WindowStatus::kNoJoint);
  CHECK(windows[0].reason == "synthetic: the recording has no joint HAND_LEFT");
  CHECK(TakeWindow(rec, JointChoice::ActiveHand()).status == WindowStatus::kNoJoint);

  // The skeleton appears at frame 40; a tag at frame 5 lies outside the track.
  const std::vector<std::int64_t> long_ts = Exact30Hz(250);
  Recording late = Synthetic({Joint::kHandRight}, long_ts, [](std::size_t f, Joint) {
    return f < 40 ? Point3{0.0F, 0.0F, 0.0F} : Point3{1.0F, 1.0F, 1.0F};
  });
  late.tags = {TagAt(long_ts[5], 7), TagAt(long_ts[45], 8)};
  windows = TagWindows(late, JointChoice::Named(Joint::kHandRight));
  REQUIRE(windows.size() == 2);
  CHECK(windows[0].status == WindowStatus::kTagOutsideTrack);
  CHECK(windows[0].reason == "the tag lies outside the span in which the skeleton is tracked (1.333 s to 8.300 s)");
  CHECK(windows[1].accepted());
  CHECK(windows[1].first_frame == 0);
}

TEST_CASE("streams: a single take yields its centred 150 frames") {
  const std::vector<std::int64_t> ts = Exact30Hz(200);
  const Recording rec =
      Synthetic({Joint::kHandRight}, ts, [](std::size_t f, Joint) { return Ramp(static_cast<double>(f) / 30.0); });
  const RecordedWindow w = TakeWindow(rec, JointChoice::Named(Joint::kHandRight));
  CHECK(w.accepted());
  CHECK_FALSE(w.tag);
  CHECK(w.first_frame == 25);
  REQUIRE(w.frames.size() == kWindowFrames);
  CHECK(w.frames[0][0] == doctest::Approx(Ramp(25.0 / 30.0)[0]));
  CHECK(CutWindows(rec, JointChoice::Named(Joint::kHandRight)).size() == 1);

  const Recording ges04 = ReadRecording(kTakes + "/Ges04_comehere.csv");
  const Track track = Resample(ges04, Joint::kHandLeft);
  const RecordedWindow take = TakeWindow(ges04, JointChoice::Named(Joint::kHandLeft));
  REQUIRE(take.accepted());
  CHECK(take.first_frame == (track.size() - kWindowFrames) / 2);
}

TEST_CASE("streams: body-relative windows: the same movement by a person elsewhere and twice as tall") {
  // The hand circles 0.3 torso lengths around a point in front of the chest; person B stands
  // 1.5 m to the side with a torso of 1 m instead of 0.5 m.
  const std::vector<std::int64_t> ts = Exact30Hz(200);
  const auto person = [](float dx, float torso) {
    return [dx, torso](std::size_t f, Joint j) -> Point3 {
      const float a = static_cast<float>(f) * 0.1F;
      if (j == Joint::kHipCenter) return {dx, 1.0F, 2.0F};
      if (j == Joint::kShoulderCenter) return {dx, 1.0F + torso, 2.0F};
      return {dx + torso * 0.3F * std::cos(a), 1.0F + torso * (0.8F + 0.3F * std::sin(a)), 2.0F - torso * 0.4F};
    };
  };
  const std::vector<Joint> joints = {Joint::kHipCenter, Joint::kShoulderCenter, Joint::kHandRight};
  const Recording a = Synthetic(joints, ts, person(0.0F, 0.5F));
  const Recording b = Synthetic(joints, ts, person(1.5F, 1.0F));
  const JointChoice hand = JointChoice::Named(Joint::kHandRight);
  const RecordedWindow sa = TakeWindow(a, hand);
  const RecordedWindow sb = TakeWindow(b, hand);
  const RecordedWindow ba = TakeWindow(a, hand, DescriptorFrame::kBody);
  const RecordedWindow bb = TakeWindow(b, hand, DescriptorFrame::kBody);
  REQUIRE((sa.accepted() && sb.accepted() && ba.accepted() && bb.accepted()));
  CHECK(sa.frames[0][0] != doctest::Approx(sb.frames[0][0]));  // in the sensor frame they differ
  for (std::size_t i = 0; i < kWindowFrames; i += 7) {
    const float angle = static_cast<float>(ba.first_frame + i) * 0.1F;
    CHECK(ba.frames[i][0] == doctest::Approx(0.3F * std::cos(angle)).epsilon(1e-5));
    CHECK(ba.frames[i][1] == doctest::Approx(0.8F + 0.3F * std::sin(angle)).epsilon(1e-5));
    CHECK(ba.frames[i][2] == doctest::Approx(-0.4F).epsilon(1e-5));
    for (std::size_t k = 0; k < 3; ++k) CHECK(bb.frames[i][k] == doctest::Approx(ba.frames[i][k]).epsilon(1e-5));
  }
  // Without the body joints: no window, and the reason names the joint.
  const Recording hand_only = Synthetic({Joint::kHandRight}, ts, person(0.0F, 0.5F));
  const RecordedWindow none = TakeWindow(hand_only, hand, DescriptorFrame::kBody);
  CHECK(none.status == beckon::host::WindowStatus::kNoJoint);
  CHECK(none.reason.find("HIP_CENTER") != std::string::npos);
  // A collapsed torso is no body: those frames are invalid, so the window is rejected for a gap.
  const Recording collapsed = Synthetic(joints, ts, [&](std::size_t f, Joint j) -> Point3 {
    if (j == Joint::kShoulderCenter && f >= 60 && f < 120) return {0.0F, 1.01F, 2.0F};
    return person(0.0F, 0.5F)(f, j);
  });
  CHECK(TakeWindow(collapsed, hand, DescriptorFrame::kBody).status == beckon::host::WindowStatus::kGap);
  CHECK(TakeWindow(collapsed, hand).accepted());
}

TEST_CASE("streams: active hand picks the hand with the longer smoothed path") {
  // A straight 1 m/frame ramp of 10 frames, smoothed with clamped ends: the ends move in by
  // 0.375 m, so the path is 9 - 2 * 0.375 = 8.25 m.
  std::vector<Point3> ramp;
  for (int i = 0; i < 10; ++i) ramp.push_back({static_cast<float>(i), 0.0F, 1.0F});
  CHECK(beckon::host::SmoothedPathLength(ramp) == doctest::Approx(8.25));
  CHECK(beckon::host::SmoothedPathLength({}) == 0.0);

  const std::vector<std::int64_t> ts = Exact30Hz(180);
  for (const Joint mover : {Joint::kHandLeft, Joint::kHandRight}) {
    INFO(beckon::host::JointName(mover));
    const Recording rec =
        Synthetic({Joint::kHandLeft, Joint::kHandRight, Joint::kHead}, ts, [&](std::size_t f, Joint j) -> Point3 {
          const double amplitude = j == mover ? 0.20 : 0.05;  // both hands move, one more
          return {static_cast<float>(0.3 + amplitude * std::sin(static_cast<double>(f) * 0.2)), 1.0F, 2.0F};
        });
    const RecordedWindow w = TakeWindow(rec, JointChoice::ActiveHand());
    REQUIRE(w.accepted());
    CHECK(w.joint == mover);
    const Track track = Resample(rec, mover);
    for (std::size_t i = 0; i < kWindowFrames; ++i) REQUIRE(w.frames[i] == track.positions[w.first_frame + i]);
    CHECK(w.reason.find("active hand by smoothed path") != std::string::npos);
  }

  // The real takes: Ges04 is a left-hand beckon, Ges01 and Ges05 right-hand gestures.
  const std::map<std::string, Joint> takes = {{"Ges04_comehere", Joint::kHandLeft},
                                              {"Ges01_wavehand", Joint::kHandRight},
                                              {"Ges05_demopoint", Joint::kHandRight}};
  for (const auto& [name, hand] : takes) {
    INFO(name);
    const std::vector<RecordedWindow> w =
        CutWindows(ReadRecording(kTakes + "/" + name + ".csv"), JointChoice::ActiveHand());
    REQUIRE(w.size() == 1);
    INFO(w[0].Describe());
    CHECK(w[0].accepted());
    CHECK(w[0].joint == hand);
  }
}

// --- the MSRC-12 subset -----------------------------------------------------------------------

TEST_CASE("streams: MSRC-12 subset windows (HAND_RIGHT, gestures 3, 6, 11)" * doctest::test_suite("slow")) {
  BECKON_NEEDS_SHARED("msrc12");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kShared + "/msrc12")) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::map<int, std::size_t> tags_by_gesture;
  std::map<std::string, std::size_t> by_status;
  std::map<int, std::size_t> accepted_by_gesture;
  std::size_t warnings = 0;
  std::string rejected;
  for (const fs::path& file : files) {
    const Recording rec = ReadRecording(file.string());
    warnings += rec.warnings.size();
    for (const auto& w : rec.warnings) MESSAGE(w.ToString());
    for (const RecordedWindow& w : CutWindows(rec, JointChoice::Named(Joint::kHandRight))) {
      ++tags_by_gesture[w.tag->msrc_gesture_id.value_or(0)];
      ++by_status[std::string(beckon::host::WindowStatusName(w.status))];
      if (w.accepted()) {
        ++accepted_by_gesture[w.tag->msrc_gesture_id.value_or(0)];
      } else {
        rejected += "\n  " + w.Describe();
      }
    }
  }
  std::string summary = std::to_string(files.size()) + " files, " + std::to_string(warnings) + " warnings;";
  for (const auto& [status, count] : by_status) summary += " " + status + " " + std::to_string(count);
  for (const auto& [gesture, count] : accepted_by_gesture) {
    summary += "; G" + std::to_string(gesture) + " accepted " + std::to_string(count) + "/" +
               std::to_string(tags_by_gesture[gesture]);
  }
  MESSAGE(summary, rejected);
  CHECK(files.size() == 50);
  CHECK(warnings == 0);
  // data/README.md says 528 (G3 172): P1_2_3_p04.tagstream lacks a final newline, so a line
  // count misses its last tag. There are 529 tags, and every window is clean: the largest
  // hole in HAND_RIGHT inside any window is 3 missing frames, interpolated.
  CHECK(tags_by_gesture == std::map<int, std::size_t>{{3, 173}, {6, 167}, {11, 189}});
  CHECK(by_status == std::map<std::string, std::size_t>{{"accepted", 529}});
}
