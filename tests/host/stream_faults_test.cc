// Stream faults cost only themselves (issue 22, item 5): a frame far ahead or far behind the
// stream's clock is dropped alone, a clock that really moved is followed, a header again starts
// a new segment, and a TCP peer that sends nothing is let go after the idle time. On the small
// MSRC-12 fixtures of tests/data/streams (no ../shared/data needed).
#include <doctest/doctest.h>

#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "datasets/dataset.h"
#include "formats/live_io.h"
#include "formats/streams.h"
#include "live/live.h"
#include "live/stream_clock.h"
#include "loopback.h"

namespace beckon::host {
namespace {

const std::string kFixtures = std::string(BECKON_SOURCE_DIR) + "/tests/data/streams/";
const std::string kPush = kFixtures + "P2_2_3_p05.csv";   // 10 x G3 Push right
const std::string kBeat = kFixtures + "P2_2_11_p05.csv";  // 10 x G11 Beat both

std::int64_t Grid(std::int64_t k) { return (k * 2000000 + 30) / 60; }

// --- the clock alone -----------------------------------------------------------------------

TEST_CASE("StreamClock: a frame far ahead or far behind is dropped alone, the clock goes on") {
  for (const std::int64_t off : {std::int64_t{10000000}, std::int64_t{-10000000}, std::int64_t{400000}, std::int64_t{-400000}}) {
    INFO("off by " << off << " us");
    StreamClock c;
    for (std::int64_t k = 0; k < 10; ++k) CHECK(c.Push(Grid(k)).pass());
    const StreamClock::Step outlier = c.Push(Grid(10) + off);
    CHECK(outlier.hold);
    CHECK(!outlier.drop_held);
    const StreamClock::Step next = c.Push(Grid(11));  // the stream's own clock again
    CHECK(next.pass());
    CHECK(next.drop_held);
    CHECK(!next.pass_held);
    for (std::int64_t k = 12; k < 20; ++k) {
      const StreamClock::Step s = c.Push(Grid(k));
      CHECK(s.pass());
      CHECK(!s.drop_held);
    }
    CHECK(c.jumps() == 0U);
  }
}

TEST_CASE("StreamClock: a repeated or slightly earlier timestamp is dropped at once, and two outliers in a row each alone") {
  StreamClock c;
  CHECK(c.Push(Grid(0)).pass());
  CHECK(c.Push(Grid(1)).pass());
  CHECK(c.Push(Grid(1)).drop);           // repeated
  CHECK(c.Push(Grid(1) - 50000).drop);   // 50 ms back
  CHECK(c.Push(Grid(2)).pass());
  CHECK(c.Push(Grid(3) + 20000000).hold);  // 20 s ahead
  const StreamClock::Step second = c.Push(Grid(3) - 30000000);  // then 30 s behind: not its follower
  CHECK(second.drop_held);
  CHECK(second.hold);
  const StreamClock::Step back = c.Push(Grid(3));
  CHECK(back.drop_held);
  CHECK(back.pass());
  CHECK(c.last() == Grid(3));
}

TEST_CASE("StreamClock: a clock that moved is followed after one frame, ahead or back, and a pause at 1 Hz is no fault") {
  StreamClock c;
  for (std::int64_t k = 0; k < 5; ++k) CHECK(c.Push(Grid(k)).pass());
  CHECK(c.Push(Grid(4) + 10000000).hold);  // the sensor paused 10 s
  StreamClock::Step s = c.Push(Grid(5) + 10000000);
  CHECK(s.pass_held);
  CHECK(!s.went_back);
  CHECK(s.pass());
  CHECK(c.Push(Grid(6) + 10000000).pass());
  CHECK(c.Push(1000).hold);  // the sensor's clock restarted
  s = c.Push(34333);
  CHECK(s.pass_held);
  CHECK(s.went_back);
  CHECK(s.pass());
  CHECK(c.jumps() == 2U);
  // A slow stream: every step a held frame its follower confirms; nothing is dropped.
  StreamClock slow;
  CHECK(slow.Push(0).pass());
  for (std::int64_t k = 1; k < 7; k += 2) {
    CHECK(slow.Push(k * 700000).hold);
    const StreamClock::Step f = slow.Push((k + 1) * 700000);
    CHECK(f.pass_held);
    CHECK(f.pass());
  }
  // The end: a frame held ahead of the clock is passed on, one behind it dropped.
  CHECK(slow.Push(20000000).hold);
  CHECK(slow.Flush());
  CHECK(slow.Push(0).hold);
  CHECK(!slow.Flush());
  CHECK(!slow.held());
}

// --- the live path over the fixtures -------------------------------------------------------

struct Spotting {
  std::unique_ptr<GngEngine> engine = std::make_unique<GngEngine>();
};

Spotting Pretrained() {
  DatasetOptions options;
  options.joint = JointChoice::Named(Joint::kHandRight);
  const Dataset data = LoadRecorded(kFixtures, {kPush, kBeat}, options);
  Spotting s;
  EngineConfig config;
  config.descriptor = data.descriptor;
  REQUIRE(s.engine->Init(config, 5) == Status::kOk);
  (void)PretrainForSpotting(*s.engine, data, 5, 5, RejectOptions{});
  return s;
}

// The wire lines of a recording (what `beckon play` sends; the header first).
std::vector<std::string> Wire(const Recording& rec) {
  const std::string text = BeckonCsvText(rec, rec.path);
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', start)) {
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

std::string WithTime(const std::string& row, std::int64_t t_us) { return std::to_string(t_us) + row.substr(row.find(',')); }

std::int64_t TimeOf(const std::string& row) { return std::stoll(row.substr(0, row.find(','))); }

// Lines through the live path as RunStream sends them (a new segment restarts the resampler
// and the spotter); no learning, so that two runs compare spot by spot.
struct Run {
  std::vector<SpotEvent> spots;
  std::size_t grid_frames = 0;
};
Run RunLines(GngEngine& engine, const std::vector<std::string>& lines, LineStream* s) {
  LiveSpotting live(engine, SpotterConfig{}, true);
  Resampler30 resampler;
  std::vector<TimedFrame> grid;
  Run run;
  auto give = [&](const StreamFrames& fed) {
    for (std::size_t i = 0; i <= fed.frames.size(); ++i) {
      if (fed.new_segment_at == i) {
        resampler.Restart();
        live.Reset(SpotterConfig{});
      }
      if (i == fed.frames.size()) break;
      if (!resampler.Push(fed.frames[i], &grid)) continue;
      for (const TimedFrame& g : grid) {
        ++run.grid_frames;
        if (auto e = live.Push(g)) run.spots.push_back(*e);
      }
    }
  };
  for (const std::string& line : lines) give(s->Feed(line));
  give(s->Finish());
  return run;
}

void CheckSameSpots(const Run& a, const Run& b) {
  REQUIRE(a.spots.size() == b.spots.size());
  for (std::size_t i = 0; i < a.spots.size(); ++i) {
    CHECK(a.spots[i].decision_s == b.spots[i].decision_s);
    CHECK(a.spots[i].distance == b.spots[i].distance);
    CHECK(a.spots[i].accepted == b.spots[i].accepted);
  }
}

TEST_CASE("live: one frame 10 s ahead (or behind) costs that frame alone, every spot of the take stays") {
  const Recording rec = ReadRecording(kPush);
  const std::vector<std::string> clean = Wire(rec);
  Spotting a = Pretrained();
  LineStream sa("clean", Joint::kHandRight);
  const Run base = RunLines(*a.engine, clean, &sa);
  REQUIRE(base.spots.size() >= 5U);
  CHECK(sa.malformed() == 0U);
  // Frame 300 of 639 (mid-take, between repetitions and inside them alike) gets a corrupt
  // timestamp; the reference is the take without that frame.
  for (const std::int64_t off : {std::int64_t{10000000}, std::int64_t{-10000000}, std::int64_t{-1000000000}}) {
    INFO("off by " << off << " us");
    const std::size_t at = 300;
    std::vector<std::string> faulty = clean;
    faulty[at] = WithTime(clean[at], TimeOf(clean[at]) + off);
    std::vector<std::string> without = clean;
    without.erase(without.begin() + static_cast<std::ptrdiff_t>(at));
    Spotting b{std::make_unique<GngEngine>(*a.engine)};
    Spotting c{std::make_unique<GngEngine>(*a.engine)};
    LineStream sb("faulty", Joint::kHandRight);
    LineStream sc("without", Joint::kHandRight);
    const Run f = RunLines(*b.engine, faulty, &sb);
    const Run w = RunLines(*c.engine, without, &sc);
    CHECK(sb.frames() == sa.frames() - 1U);  // the outlier alone is lost
    CHECK(sb.malformed() == 1U);
    CHECK(sb.off_clock() == 1U);
    CHECK(sb.clock_jumps() == 0U);
    REQUIRE(sb.errors().size() == 1U);
    CHECK(sb.errors()[0].rfind("faulty:" + std::to_string(at + 1) + ": timestamp ", 0) == 0);
    CHECK(f.grid_frames == w.grid_frames);
    CheckSameSpots(f, w);
    CHECK(f.spots.size() == base.spots.size());
  }
}

TEST_CASE("live: a stream whose clock restarts is followed from the next frame on, as a new segment") {
  const Recording rec = ReadRecording(kPush);
  const std::vector<std::string> clean = Wire(rec);
  // The second half of the take sent again on a clock that starts at 1000 us.
  std::vector<std::string> lines = clean;
  const std::int64_t origin = TimeOf(clean[1]);
  std::vector<std::string> again = {clean[0]};
  for (std::size_t i = 1; i < clean.size(); ++i) {
    const std::string row = WithTime(clean[i], TimeOf(clean[i]) - origin + 1000);
    lines.push_back(row);
    again.push_back(row);
  }
  LineStream s("restart", Joint::kHandRight);
  Spotting a = Pretrained();
  Spotting b{std::make_unique<GngEngine>(*a.engine)};
  Spotting c{std::make_unique<GngEngine>(*a.engine)};
  const Run both = RunLines(*a.engine, lines, &s);
  LineStream s1("first", Joint::kHandRight);
  LineStream s2("second", Joint::kHandRight);
  const Run first = RunLines(*b.engine, clean, &s1);
  const Run second = RunLines(*c.engine, again, &s2);
  CHECK(s.malformed() == 0U);
  CHECK(s.clock_jumps() == 1U);
  CHECK(s.segments() == 1U);
  CHECK(s.frames() == 2U * (clean.size() - 1U));  // none lost
  REQUIRE(both.spots.size() == first.spots.size() + second.spots.size());
  for (std::size_t i = 0; i < second.spots.size(); ++i) {
    CHECK(both.spots[first.spots.size() + i].distance == second.spots[i].distance);
    CHECK(both.spots[first.spots.size() + i].decision_s == second.spots[i].decision_s);
  }
}

TEST_CASE("live: a header again starts a new segment: two takes in one stream spot as the two files") {
  const Recording push = ReadRecording(kPush);
  const Recording beat = ReadRecording(kBeat);
  std::vector<std::string> lines = Wire(push);
  // The second take on the same clock, one period after the first, as `beckon play` sends it.
  Recording shifted = beat;
  const std::int64_t shift = push.timestamps_us.back() + 33333 - beat.timestamps_us.front();
  for (std::int64_t& t : shifted.timestamps_us) t += shift;
  for (Tag& t : shifted.tags) t.timestamp_us += shift;
  const std::vector<std::string> second = Wire(shifted);
  lines.insert(lines.end(), second.begin(), second.end());
  Spotting a = Pretrained();
  Spotting b{std::make_unique<GngEngine>(*a.engine)};
  Spotting c{std::make_unique<GngEngine>(*a.engine)};
  LineStream s("play", Joint::kHandRight);
  const Run both = RunLines(*a.engine, lines, &s);
  LineStream s1("a", Joint::kHandRight);
  LineStream s2("b", Joint::kHandRight);
  const Run one = RunLines(*b.engine, Wire(push), &s1);
  const Run two = RunLines(*c.engine, second, &s2);
  CHECK(s.malformed() == 0U);
  CHECK(s.segments() == 1U);
  REQUIRE(both.spots.size() == one.spots.size() + two.spots.size());
  for (std::size_t i = 0; i < both.spots.size(); ++i) {
    const SpotEvent& want = i < one.spots.size() ? one.spots[i] : two.spots[i - one.spots.size()];
    CHECK(both.spots[i].decision_s == want.decision_s);
    CHECK(both.spots[i].distance == want.distance);
  }
  // A header that is no header is an error, and the rows after it keep the old one.
  LineStream bad("bad", Joint::kHandRight);
  std::vector<std::string> broken = Wire(push);
  broken.insert(broken.begin() + 100, "timestamp_us,NO_SUCH_JOINT.x,NO_SUCH_JOINT.y,NO_SUCH_JOINT.z");
  Spotting d{std::make_unique<GngEngine>(*a.engine)};
  (void)RunLines(*d.engine, broken, &bad);
  CHECK(bad.malformed() == 1U);
  CHECK(bad.segments() == 0U);
  CHECK(bad.frames() == push.frame_count());
}

// --- a silent TCP peer ---------------------------------------------------------------------

int Connect(int port) {
  const int fd = test::ConnectLoopback(port);
  REQUIRE(fd >= 0);
  return fd;
}

void SendAll(int fd, const std::string& text) { REQUIRE(test::SendAllBytes(fd, text)); }

TEST_CASE("live: a TCP peer that sends nothing is let go after the idle time, and the waiting sensor is read") {
  using Clock = std::chrono::steady_clock;
  const auto idle = std::chrono::milliseconds(300);
  LineSource source(ParseEndpoint("tcp://127.0.0.1:0", false, false), LineStream::kMaxLineBytes,
                    std::chrono::milliseconds(5000), idle);
  const int silent = Connect(source.port());  // first in the queue, never sends a byte
  const int sensor = Connect(source.port());  // waits behind it, its lines already sent
  SendAll(sensor, "timestamp_us,HIP_CENTER.x,HIP_CENTER.y,HIP_CENTER.z\n1000,0,0,2.5\n34333,0,0,2.5\n");
  ::close(sensor);
  std::string line;
  REQUIRE(source.Next(&line) == LineSource::Event::kConnected);
  const auto accepted = Clock::now();
  REQUIRE(source.Next(&line) == LineSource::Event::kIdle);
  const auto held = Clock::now() - accepted;
  CHECK(held >= idle);
  CHECK(held < idle + std::chrono::milliseconds(1500));
  REQUIRE(source.Next(&line) == LineSource::Event::kConnected);
  std::vector<std::string> got;
  for (LineSource::Event e = source.Next(&line); e == LineSource::Event::kLine; e = source.Next(&line)) got.push_back(line);
  CHECK(got.size() == 3U);
  ::close(silent);

  // A peer that sent a header and then nothing is let go too; one that keeps sending is not.
  LineSource second(ParseEndpoint("tcp://127.0.0.1:0", false, false), LineStream::kMaxLineBytes,
                    std::chrono::milliseconds(5000), idle);
  const int quiet = Connect(second.port());
  SendAll(quiet, "timestamp_us,HIP_CENTER.x,HIP_CENTER.y,HIP_CENTER.z\n1000,0,0,");  // and half a row
  REQUIRE(second.Next(&line) == LineSource::Event::kConnected);
  REQUIRE(second.Next(&line) == LineSource::Event::kLine);
  const auto last_line = Clock::now();
  REQUIRE(second.Next(&line) == LineSource::Event::kIdle);
  CHECK(Clock::now() - last_line >= idle);
  CHECK(second.partial_bytes() == 9U);  // "1000,0,0,"
  ::close(quiet);
}

TEST_CASE("live: RunStream lets a silent peer go and spots the sensor behind it, and the idle peer is counted as gone") {
  const Recording rec = ReadRecording(kPush);
  std::string wire;
  for (const std::string& line : Wire(rec)) wire += line + "\n";
  LineSource source(ParseEndpoint("tcp://127.0.0.1:0", false, false), LineStream::kMaxLineBytes,
                    std::chrono::milliseconds(5000), std::chrono::milliseconds(200));
  const int silent = Connect(source.port());
  std::thread sensor([port = source.port(), &wire] {
    const int fd = Connect(port);
    SendAll(fd, wire);
    ::close(fd);
  });
  LineStream lines("tcp", Joint::kHandRight);
  Resampler30 resampler;
  std::size_t connected = 0;
  StreamHooks hooks;
  hooks.connected = [&] { ++connected; };
  RunStream(source, true, 5000, 2, lines, resampler, hooks);  // the silent peer, then the sensor
  sensor.join();
  ::close(silent);
  CHECK(connected == 2U);
  CHECK(lines.frames() == rec.frame_count());
  CHECK(lines.malformed() == 0U);
}

}  // namespace
}  // namespace beckon::host
