// Live input (live.h): resampling, the beckon-CSV line stream under hostile input, spotting a
// stream exactly as the file it came from, and the scoring of docs/results.md, "Spotting and
// rejection".
#include <doctest/doctest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "datasets/dataset.h"
#include "live/live.h"
#include "formats/live_io.h"
#include "formats/model_file.h"
#include "teach/teach.h"
#include "beckon/model_image.h"
#include "loopback.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace beckon::host {
namespace {

const std::string kData = std::string(BECKON_SHARED_DATA_DIR) + "/msrc12/";

TimedFrame At(std::int64_t t_us, float x) {
  TimedFrame f;
  f.t_us = t_us;
  f.joints.hip_centre = Vec3(0.0F, 0.0F, 2.5F);
  f.joints.shoulder_centre = Vec3(0.0F, 0.5F, 2.5F);
  f.joints.hand = Vec3(x, 0.2F, 2.3F);
  return f;
}

std::int64_t Grid(std::int64_t k) { return (k * 2000000 + 30) / 60; }

TEST_CASE("Resampler30: exact 30 Hz passes through, a dropped frame is interpolated, a long gap restarts") {
  Resampler30 r;
  std::vector<TimedFrame> out;
  std::vector<TimedFrame> all;
  auto push = [&](const TimedFrame& f) {
    const bool taken = r.Push(f, &out);
    all.insert(all.end(), out.begin(), out.end());
    return taken;
  };
  for (std::int64_t k = 0; k < 5; ++k) CHECK(push(At(Grid(k), static_cast<float>(k))));
  CHECK(all.size() == 5U);
  CHECK(push(At(Grid(7), 7.0F)));  // frames 5 and 6 dropped: interpolated on the grid
  REQUIRE(all.size() == 8U);
  CHECK(all[5].t_us == Grid(5));
  CHECK(all[5].joints.hand[0] == doctest::Approx(5.0F).epsilon(1e-4));
  CHECK(all[6].joints.hand[0] == doctest::Approx(6.0F).epsilon(1e-4));
  CHECK(!push(At(Grid(7), 9.0F)));      // not after the previous frame
  TimedFrame lost = At(Grid(8), 8.0F);
  lost.joints.hip_centre = Vec3::Zero();
  CHECK(!push(lost));                    // untracked
  CHECK(push(At(Grid(20), 20.0F)));      // 12 missing: not bridged
  CHECK(r.gaps() == 1U);
  CHECK(all.size() == 9U);
  CHECK(all.back().t_us == Grid(20));
}

// The beckon-CSV lines of a recording, as `beckon play` sends them.
std::vector<std::string> WireLines(const Recording& rec, const test::TempDir& dir) {
  const std::string path = dir.Path("wire.csv");
  WriteBeckonCsv(rec, path);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST_CASE("LineStream: every hostile line is counted and reported, and none is a frame") {
  LineStream s("test", Joint::kHandRight);
  CHECK(s.Feed("garbage, not a header").frames.empty());
  CHECK(!s.has_header());
  CHECK(s.Feed("timestamp_us,HIP_CENTER.x,HIP_CENTER.y,HIP_CENTER.z,SHOULDER_CENTER.x,SHOULDER_CENTER.y,"
               "SHOULDER_CENTER.z,HAND_RIGHT.x,HAND_RIGHT.y,HAND_RIGHT.z,gesture")
            .frames.empty());
  REQUIRE(s.has_header());
  CHECK(s.Feed("1000,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3,").frames.size() == 1U);
  const StreamFrames tagged = s.Feed("34333,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3,G3 Push right");
  REQUIRE(tagged.frames.size() == 1U);
  CHECK(tagged.frames.front().tag->msrc_gesture_id == 3);
  const std::vector<std::string> hostile = {
      "nonsense",
      "67666,0,0,2.5,0,0.5,2.5,nan,0.2,2.3,",
      "67666,0,0,2.5,0,0.5,2.5,inf,0.2,2.3,",
      "67666,0,0,2.5,0,0.5,2.5,1e39,0.2,2.3,",
      "67666,0,0,2.5,0,0.5,2.5,0.3,0.2,",
      "67666,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3,x,y",
      "34333,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3,",  // timestamp does not increase
      "67666,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3\x01,",
      std::string(LineStream::kMaxLineBytes + 1, '7'),
  };
  for (const std::string& line : hostile) CHECK(s.Feed(line).frames.empty());
  CHECK(s.malformed() == hostile.size() + 1U);  // and the bad header
  CHECK(s.frames() == 2U);
  REQUIRE(!s.errors().empty());
  CHECK(s.errors().back().rfind("test:13: ", 0) == 0);  // the stream's own line number
  CHECK(s.errors()[2].find("not finite") != std::string::npos);
  CHECK(s.Feed("67666,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3,").frames.size() == 1U);  // and it goes on
}

TEST_CASE("live stream: an over-long or cut-off line is reported with its own number, a cut-off over-long last line too (issue 24)") {
  LineSource source(ParseEndpoint("tcp://127.0.0.1:0", false, false), LineStream::kMaxLineBytes, std::chrono::milliseconds(5000));
  const std::string header =
      "timestamp_us,HIP_CENTER.x,HIP_CENTER.y,HIP_CENTER.z,SHOULDER_CENTER.x,SHOULDER_CENTER.y,SHOULDER_CENTER.z,"
      "HAND_RIGHT.x,HAND_RIGHT.y,HAND_RIGHT.z";
  // Three times the limit: the source must skip it (a line just over the limit can arrive whole
  // and be refused by LineStream::Feed instead, with its own number as well).
  const std::string too_long(3 * LineStream::kMaxLineBytes, '7');
  // Line 1 header, 2 a frame, 3 over-long, 4 a frame, 5 over-long and cut off by the end.
  const std::string wire = header + "\n1000,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3\n" + too_long +
                           "\n34333,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3\n" + too_long;
  std::thread peer([port = source.port(), &wire] {
    const int fd = test::ConnectLoopback(port);
    if (fd >= 0) {
      (void)test::SendAllBytes(fd, wire);
      ::close(fd);
    }
  });
  LineStream lines("tcp", Joint::kHandRight);
  Resampler30 resampler;
  RunStream(source, true, 5000, 1, lines, resampler, StreamHooks{});
  peer.join();
  CHECK(lines.frames() == 2U);
  CHECK(lines.lines() == 5U);
  CHECK(lines.malformed() == 2U);
  REQUIRE(lines.errors().size() == 2U);
  CHECK(lines.errors()[0].rfind("tcp:3: line longer than 65536 bytes refused", 0) == 0);
  CHECK(lines.errors()[1].rfind("tcp:5: line longer than 65536 bytes refused, cut off by the end of the stream (", 0) == 0);

  // A cut-off line of ordinary length: its own number too.
  LineSource again(ParseEndpoint("tcp://127.0.0.1:0", false, false), LineStream::kMaxLineBytes, std::chrono::milliseconds(5000));
  const std::string cut = header + "\n1000,0,0,2.5,0,0.5,2.5,0.3,0.2,2.3\n34333,0,0,2.5";
  std::thread second([port = again.port(), &cut] {
    const int fd = test::ConnectLoopback(port);
    if (fd >= 0) {
      (void)test::SendAllBytes(fd, cut);
      ::close(fd);
    }
  });
  LineStream cut_lines("tcp", Joint::kHandRight);
  RunStream(again, true, 5000, 1, cut_lines, resampler, StreamHooks{});
  second.join();
  REQUIRE(cut_lines.errors().size() == 1U);
  CHECK(cut_lines.errors()[0] == "tcp:3: stream closed mid-line (13 bytes dropped)");
}

struct Spotting {
  std::unique_ptr<GngEngine> engine = std::make_unique<GngEngine>();
  float threshold = 0.0F;
};

Spotting Pretrained() {
  DatasetOptions options;
  options.joint = JointChoice::Named(Joint::kHandRight);
  const Dataset data = LoadRecorded(kData, {kData + "P3_1_3_p01.csv", kData + "P3_1_6_p01.csv", kData + "P3_1_11_p01.csv"},
                                    options);
  Spotting s;
  EngineConfig config;
  config.descriptor = data.descriptor;
  REQUIRE(s.engine->Init(config, 5) == Status::kOk);
  s.threshold = PretrainForSpotting(*s.engine, data, 5, 5, RejectOptions{});
  return s;
}

std::vector<std::uint8_t> Image(const GngEngine& e) {
  std::vector<std::uint8_t> bytes(64 * 1024);
  std::size_t size = 0;
  REQUIRE(SaveModelImage(e, bytes.data(), bytes.size(), &size) == Status::kOk);
  bytes.resize(size);
  return bytes;
}

// Runs lines through the live path, rewarding every accepted spot +1 (so the model changes).
std::vector<SpotEvent> RunLines(GngEngine& engine, const std::vector<std::string>& lines, LineStream* s) {
  LiveSpotting live(engine, SpotterConfig{}, true);
  Resampler30 resampler;
  std::vector<TimedFrame> grid;
  std::vector<SpotEvent> events;
  auto give = [&](const StreamFrames& fed) {
    REQUIRE(!fed.new_segment_at);  // one segment: these streams hold no header again
    for (const TimedFrame& f : fed.frames) {
      if (!resampler.Push(f, &grid)) continue;
      for (const TimedFrame& g : grid) {
        if (auto e = live.Push(g)) {
          events.push_back(*e);
          if (e->accepted) REQUIRE(engine.Reward(Reward::kGood) == Status::kOk);
        }
      }
    }
  };
  for (const std::string& line : lines) give(s->Feed(line));
  give(s->Finish());
  return events;
}

TEST_CASE("live: a stream with hostile lines spots and learns exactly as the clean stream, the model is byte-identical") {
  BECKON_NEEDS_SHARED("msrc12");
  const test::TempDir dir;
  const Recording rec = ReadRecording(kData + "P3_2_3_p02.csv");
  const std::vector<std::string> clean = WireLines(rec, dir);
  std::vector<std::string> dirty;
  std::size_t inserted = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    dirty.push_back(clean[i]);
    if (i == 0 || i % 50 != 0) continue;
    const std::string cut = clean[i].substr(0, clean[i].size() / 2);  // a row cut mid-line
    for (const std::string& bad : {std::string("\x7f\x45LF\x02\x01"), cut, std::string("1e999") + clean[i].substr(clean[i].find(',')),
                                   clean[i] /* the same timestamp again */, std::string(70000, 'A')}) {
      dirty.push_back(bad);
      ++inserted;
    }
  }
  Spotting a = Pretrained();
  Spotting b{std::make_unique<GngEngine>(*a.engine), a.threshold};
  LineStream sa("clean", Joint::kHandRight);
  LineStream sb("dirty", Joint::kHandRight);
  const std::vector<SpotEvent> ea = RunLines(*a.engine, clean, &sa);
  const std::vector<SpotEvent> eb = RunLines(*b.engine, dirty, &sb);
  CHECK(sa.malformed() == 0U);
  CHECK(sb.malformed() == inserted);
  CHECK(sb.frames() == sa.frames());
  REQUIRE(ea.size() == eb.size());
  CHECK(ea.size() >= 5U);  // about ten repetitions in the take
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < ea.size(); ++i) {
    CHECK(ea[i].decision_s == eb[i].decision_s);
    CHECK(ea[i].accepted == eb[i].accepted);
    CHECK(ea[i].node == eb[i].node);
    accepted += ea[i].accepted ? 1U : 0U;
  }
  CHECK(accepted > 0U);
  CHECK(Image(*a.engine) == Image(*b.engine));
}

TEST_CASE("live: nothing but hostile input and rest leaves the model byte-identical") {
  BECKON_NEEDS_SHARED("msrc12");
  Spotting s = Pretrained();
  const std::vector<std::uint8_t> before = Image(*s.engine);
  std::vector<std::string> lines = {"timestamp_us,HIP_CENTER.x,HIP_CENTER.y,HIP_CENTER.z,SHOULDER_CENTER.x,"
                                    "SHOULDER_CENTER.y,SHOULDER_CENTER.z,HAND_RIGHT.x,HAND_RIGHT.y,HAND_RIGHT.z"};
  for (int k = 0; k < 600; ++k) {
    const std::string t = std::to_string(Grid(k));
    lines.push_back(t + ",0,0,2.5,0,0.5,2.5,0.1,0.1,2.4");  // hand at rest by the hip
    if (k % 3 == 0) lines.push_back(std::to_string(Grid(k) + 1) + ",0,0,2.5,0,0.5,2.5,1e30,1e30,1e30");  // absurd: refused
    if (k % 7 == 0) lines.push_back("\xff\xfe garbage");
  }
  LineStream stream("rest", Joint::kHandRight);
  const std::vector<SpotEvent> events = RunLines(*s.engine, lines, &stream);
  CHECK(events.empty());
  // Garbage (k % 7 == 0: 86 lines) and, since the readers refuse implausible coordinates with
  // their line and field (issue 12), the 1e30 frames too (k % 3 == 0: 200 lines).
  CHECK(stream.malformed() == 86U + 200U);
  CHECK(Image(*s.engine) == before);
}

TEST_CASE("live: spotting a recording and its wire lines gives the same spots") {
  BECKON_NEEDS_SHARED("msrc12");
  const test::TempDir dir;
  const Recording rec = ReadRecording(kData + "P2_1_11_p03.csv");
  Spotting a = Pretrained();
  Spotting b{std::make_unique<GngEngine>(*a.engine), a.threshold};
  LiveSpotting live(*a.engine, SpotterConfig{}, true);
  Resampler30 resampler;
  std::vector<TimedFrame> grid;
  std::vector<SpotEvent> from_file;
  for (const TimedFrame& f : LiveFrames(rec, Joint::kHandRight)) {
    if (!resampler.Push(f, &grid)) continue;
    for (const TimedFrame& g : grid) {
      if (auto e = live.Push(g)) from_file.push_back(*e);
    }
  }
  // No rewards here: both engines decide on the same frames with the same state.
  LineStream s("wire", Joint::kHandRight);
  LiveSpotting live_b(*b.engine, SpotterConfig{}, true);
  Resampler30 rb;
  std::vector<SpotEvent> from_wire;
  for (const std::string& line : WireLines(rec, dir)) {
    for (const TimedFrame& f : s.Feed(line).frames) {
      if (!rb.Push(f, &grid)) continue;
      for (const TimedFrame& g : grid) {
        if (auto e = live_b.Push(g)) from_wire.push_back(*e);
      }
    }
  }
  REQUIRE(from_file.size() == from_wire.size());
  CHECK(from_file.size() >= 5U);
  for (std::size_t i = 0; i < from_file.size(); ++i) {
    CHECK(from_file[i].decision_s == from_wire[i].decision_s);
    CHECK(from_file[i].distance == from_wire[i].distance);
    CHECK(from_file[i].accepted == from_wire[i].accepted);
  }
}

TEST_CASE("live: the rejection threshold travels in the model image, and without one nothing is rejected") {
  BECKON_NEEDS_SHARED("msrc12");
  Spotting a = Pretrained();
  REQUIRE(a.engine->has_rejection_threshold());
  CHECK(a.engine->rejection_threshold() == a.threshold);
  CHECK(a.threshold > 0.0F);
  const std::vector<std::uint8_t> image = Image(*a.engine);
  auto b = std::make_unique<GngEngine>();
  REQUIRE(b->Init(a.engine->config(), 99) == Status::kOk);
  CHECK(!b->has_rejection_threshold());
  REQUIRE(LoadModelImage(*b, image.data(), image.size()) == Status::kOk);
  REQUIRE(b->has_rejection_threshold());
  CHECK(b->rejection_threshold() == a.threshold);
  // A tight threshold (kept in the image like the derived one) makes some spots unknown; the
  // loaded engine judges every spot as the saved one, and without a threshold accepts all.
  REQUIRE(a.engine->SetRejectionThreshold(0.5F * a.threshold) == Status::kOk);
  const std::vector<std::uint8_t> tight = Image(*a.engine);
  REQUIRE(LoadModelImage(*b, tight.data(), tight.size()) == Status::kOk);
  auto c = std::make_unique<GngEngine>(*b);
  c->ClearRejectionThreshold();
  const test::TempDir dir;
  const std::vector<std::string> lines = WireLines(ReadRecording(kData + "P2_1_11_p03.csv"), dir);
  LineStream sa("a", Joint::kHandRight);
  LineStream sb("b", Joint::kHandRight);
  LineStream sc("c", Joint::kHandRight);
  const std::vector<SpotEvent> ea = RunLines(*a.engine, lines, &sa);
  const std::vector<SpotEvent> eb = RunLines(*b, lines, &sb);
  const std::vector<SpotEvent> ec = RunLines(*c, lines, &sc);
  REQUIRE(ea.size() == eb.size());
  REQUIRE(ea.size() == ec.size());
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < ea.size(); ++i) {
    CHECK(ea[i].accepted == eb[i].accepted);
    CHECK(ea[i].node == eb[i].node);
    unknown += ea[i].accepted ? 0U : 1U;
  }
  CHECK(unknown > 0U);
  std::size_t accepted_c = 0;
  for (const SpotEvent& e : ec) accepted_c += e.accepted ? 1U : 0U;
  CHECK(accepted_c == ec.size());
}

TEST_CASE("teach --stream: the session's threshold is kept in its model file and used again after a load") {
  const test::TempDir dir;
  const std::string path = dir.Path("teach.bkmi");
  const TeachData data = LoadTeachData("ideal", DatasetOptions{}, 1);
  TeachConfig config;
  config.pretrain_epochs = 5;
  config.model_path = path;
  TeachLiveConfig live;
  float derived = 0.0F;
  {
    TeachSession session(data, config);
    session.EnableLive(live);
    derived = session.State()["live"]["threshold"].get<float>();
    CHECK(derived > 0.0F);
    (void)session.Save();
  }
  const std::optional<std::vector<std::uint8_t>> image = ReadFileBytes(path);
  REQUIRE(image);
  EngineConfig stored;
  REQUIRE(ReadModelImageConfig(image->data(), image->size(), &stored) == Status::kOk);
  auto engine = std::make_unique<GngEngine>();
  REQUIRE(engine->Init(stored, 1) == Status::kOk);
  REQUIRE(LoadModelImage(*engine, image->data(), image->size()) == Status::kOk);
  REQUIRE(engine->has_rejection_threshold());
  CHECK(std::fabs(engine->rejection_threshold() - derived) < 1e-3F);  // the page rounds to 3 places
  // A session that loads the file judges by the stored threshold, even with other options.
  live.reject.scale = 2.0;
  TeachSession again(data, config);
  again.EnableLive(live);
  CHECK(again.State()["live"]["threshold"].get<float>() == doctest::Approx(derived).epsilon(1e-3));
}

TEST_CASE("Evaluate: within 3 s after the tag and inside the window, one spot per tag, shares") {
  const std::int64_t s = 1000000;
  std::vector<EvalTag> tags = {
      {"a", 10 * s, "G3", true},  // matched by the spot deciding at 12.4 s
      {"a", 20 * s, "G3", true},  // its spot decides 3.5 s later: missed
      {"a", 30 * s, "G1", false},  // matched, but by an unknown spot: rejected
      {"a", 40 * s, "G1", false},  // matched by an accepted spot: not rejected
      {"b", 10 * s, "G6", true},  // the only spot near it is in file a: missed
  };
  std::vector<EvalSpot> spots = {
      {"a", 12400000, 7400000, 12400000, true},
      {"a", 12500000, 7500000, 12500000, true},  // a second spot for tag 1: unmatched
      {"a", 23500000, 18500000, 23500000, true},
      {"a", 31000000, 26000000, 31000000, false},
      {"a", 42000000, 37000000, 42000000, true},
      {"a", 11000000, 10500000, 11000000, true},  // window starts after the tag: no match
  };
  const SpotScore r = Evaluate(tags, spots);
  CHECK(r.tags == 5U);
  CHECK(r.in_vocabulary == 3U);
  CHECK(r.out_of_vocabulary == 2U);
  CHECK(r.spotted == 6U);
  CHECK(r.matched == 3U);
  CHECK(r.precision == doctest::Approx(3.0 / 6.0));
  CHECK(r.recall == doctest::Approx(3.0 / 5.0));
  CHECK(r.f1 == doctest::Approx(2.0 * 0.5 * 0.6 / 1.1));
  CHECK(r.latency_median_s == doctest::Approx(2.0));  // 2.4, 1.0, 2.0
  CHECK(r.accepted_in_vocabulary == doctest::Approx(1.0 / 3.0));
  CHECK(r.rejected_out_of_vocabulary == doctest::Approx(0.5));
}

}  // namespace
}  // namespace beckon::host
