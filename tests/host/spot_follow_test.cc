// The person spotter (SpotMode::kFollow, issue 22) on real recordings: a mirrored recording is
// spotted with the same repetitions, a recording without rest between repetitions loses at most
// one in ten, and the summary's figures that count what moves the robot.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "beckon/spotter.h"
#include "datasets/dataset.h"
#include "formats/streams.h"
#include "live/live.h"
#include "shared_data.h"

namespace beckon::host {
namespace {

const std::string kStreams = std::string(BECKON_SOURCE_DIR) + "/tests/data/streams/";

SpotterConfig Follow() {
  SpotterConfig c;
  c.mode = SpotMode::kFollow;
  return c;
}

struct Spotted {
  std::vector<Spot> spots;
  std::vector<EvalSpot> eval;
  std::vector<EvalTag> tags;
  std::size_t matched = 0;
};

// The recording through the live path (LiveFrames, Resampler30) into a kFollow spotter alone.
Spotted SpotRecording(const Recording& rec, Joint hand) {
  Spotted out;
  Spotter spotter;
  REQUIRE(spotter.Init(Follow()) == Status::kOk);
  Resampler30 resampler;
  std::vector<TimedFrame> grid;
  std::vector<std::int64_t> times;
  for (const TimedFrame& f : LiveFrames(rec, hand)) {
    if (!resampler.Push(f, &grid)) continue;
    for (const TimedFrame& g : grid) {
      Spot spot;
      bool due = false;
      if (spotter.Push(g.joints, &spot, &due) != Status::kOk) continue;
      times.push_back(g.t_us);
      if (!due) continue;
      out.spots.push_back(spot);
      out.eval.push_back({"f", g.t_us, times[spot.first], g.t_us, true});
    }
  }
  for (const Tag& t : rec.tags) out.tags.push_back({"f", t.timestamp_us, t.gesture, true});
  out.matched = Evaluate(out.tags, out.eval).matched;
  return out;
}

Joint Mirror(Joint j) {
  switch (j) {
    case Joint::kShoulderLeft: return Joint::kShoulderRight;
    case Joint::kShoulderRight: return Joint::kShoulderLeft;
    case Joint::kElbowLeft: return Joint::kElbowRight;
    case Joint::kElbowRight: return Joint::kElbowLeft;
    case Joint::kWristLeft: return Joint::kWristRight;
    case Joint::kWristRight: return Joint::kWristLeft;
    case Joint::kHandLeft: return Joint::kHandRight;
    case Joint::kHandRight: return Joint::kHandLeft;
    case Joint::kHipLeft: return Joint::kHipRight;
    case Joint::kHipRight: return Joint::kHipLeft;
    case Joint::kKneeLeft: return Joint::kKneeRight;
    case Joint::kKneeRight: return Joint::kKneeLeft;
    case Joint::kAnkleLeft: return Joint::kAnkleRight;
    case Joint::kAnkleRight: return Joint::kAnkleLeft;
    case Joint::kFootLeft: return Joint::kFootRight;
    case Joint::kFootRight: return Joint::kFootLeft;
    default: return j;
  }
}

// The same performance by a mirror image of the person: x negated, left and right swapped.
Recording Mirrored(const Recording& rec) {
  Recording m = rec;
  for (Joint& j : m.joints) j = Mirror(j);
  for (Point3& p : m.positions) p[0] = -p[0];
  return m;
}

float Extension(const Recording& rec, std::size_t k, std::size_t hand, std::size_t hip, std::size_t shoulder) {
  const Point3& h = rec.position(k, hand);
  const Point3& c = rec.position(k, hip);
  const Point3& s = rec.position(k, shoulder);
  const float torso = std::hypot(s[0] - c[0], s[1] - c[1], s[2] - c[2]);
  return std::hypot(h[0] - c[0], h[1] - c[1], h[2] - c[2]) / torso;
}

// The person no longer returns to rest between repetitions: from the first tag's movement to the
// last tag, whenever a hand that gestures would sink below `share` of its way from rest (its
// median extension) to its reach (95th percentile), it is held where it crossed that level (its
// position relative to the shoulder centre frozen) until the next repetition lifts it again.
Recording HeldBetweenRepetitions(const Recording& rec, float share) {
  Recording out = rec;
  const std::size_t hip = *rec.JointIndex(Joint::kHipCenter);
  const std::size_t shoulder = *rec.JointIndex(Joint::kShoulderCenter);
  const std::int64_t from = rec.tags.front().timestamp_us - 1000000;
  const std::int64_t to = rec.tags.back().timestamp_us;
  for (Joint hj : {Joint::kHandRight, Joint::kHandLeft}) {
    const std::size_t hand = *rec.JointIndex(hj);
    std::vector<float> e;
    for (std::size_t k = 0; k < rec.frame_count(); ++k) {
      if (rec.is_tracked(k, hand) && rec.is_tracked(k, hip) && rec.is_tracked(k, shoulder)) {
        e.push_back(Extension(rec, k, hand, hip, shoulder));
      }
    }
    std::sort(e.begin(), e.end());
    const float rest = e[e.size() / 20];
    const float reach = e[e.size() * 95 / 100];
    if (reach - rest < 0.2F) continue;  // this hand does not gesture
    const float level = rest + share * (reach - rest);
    bool held = false;
    Point3 offset{};
    for (std::size_t k = 0; k < rec.frame_count(); ++k) {
      if (!rec.is_tracked(k, hand) || !rec.is_tracked(k, hip) || !rec.is_tracked(k, shoulder)) continue;
      const std::int64_t t = rec.timestamps_us[k];
      const Point3& s = rec.position(k, shoulder);
      if (t < from || t > to || Extension(rec, k, hand, hip, shoulder) >= level) {
        const Point3& h = rec.position(k, hand);
        offset = {h[0] - s[0], h[1] - s[1], h[2] - s[2]};
        held = t >= from && t <= to;
        continue;
      }
      if (held) out.positions[k * rec.joint_count() + hand] = {s[0] + offset[0], s[1] + offset[1], s[2] + offset[2]};
    }
  }
  return out;
}

TEST_CASE("follow spotter: a mirrored recording is spotted with the same repetitions, by the other hand") {
  for (const char* name : {"P2_2_3_p05.csv", "P2_2_11_p05.csv"}) {
    CAPTURE(name);
    const Recording rec = ReadRecording(kStreams + name);
    const Spotted a = SpotRecording(rec, Joint::kHandRight);
    const Spotted b = SpotRecording(Mirrored(rec), Joint::kHandLeft);
    CHECK(a.matched >= 9U);  // of 10 repetitions
    REQUIRE(a.spots.size() == b.spots.size());
    for (std::size_t i = 0; i < a.spots.size(); ++i) {
      CHECK(a.spots[i].first == b.spots[i].first);
      CHECK(a.spots[i].due == b.spots[i].due);
      CHECK(a.spots[i].centre == b.spots[i].centre);
    }
    CHECK(a.matched == b.matched);
  }
}

TEST_CASE("follow spotter: repetitions without a return to rest lose at most one in ten") {
  for (const char* name : {"P2_2_3_p05.csv", "P2_2_11_p05.csv"}) {
    for (float share : {0.3F, 0.5F}) {
      CAPTURE(name);
      CAPTURE(share);
      const Recording rec = ReadRecording(kStreams + name);
      const Spotted original = SpotRecording(rec, Joint::kHandRight);
      const Recording held = HeldBetweenRepetitions(rec, share);
      REQUIRE(held.positions != rec.positions);  // the construction changed something
      const Spotted h = SpotRecording(held, Joint::kHandRight);
      const std::size_t tags = rec.tags.size();
      CHECK(h.matched + (tags + 9U) / 10U >= original.matched);
      // The extension spotter needs the rest: shown, not required.
      MESSAGE(std::string(name) << " share " << share << ": " << original.matched << " -> " << h.matched << " of " << tags);
    }
  }
}

TEST_CASE("Evaluate: accepted_f1 counts a vocabulary tag only when its spot is accepted; latency p90") {
  std::vector<EvalTag> tags;
  std::vector<EvalSpot> spots;
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t = 10000000LL * i;
    tags.push_back({"f", t, i < 6 ? "G3" : "G1", i < 6});
    // Every tag spotted i * 0.1 s after it; vocabulary spots 0..4 accepted, 5 not; of the
    // others, 6 accepted (a false alarm), 7..9 rejected.
    const bool accepted = i < 5 || i == 6;
    spots.push_back({"f", t + 100000LL * i, t - 1000000, t + 100000LL * i, accepted});
  }
  spots.push_back({"f", 5000000, 4000000, 5000000, true});  // matches nothing: a false alarm too
  const SpotScore s = Evaluate(tags, spots);
  CHECK(s.matched == 10U);
  CHECK(s.recall == doctest::Approx(1.0));
  CHECK(s.precision == doctest::Approx(10.0 / 11.0));
  CHECK(s.accepted == 7U);
  CHECK(s.accepted_recall == doctest::Approx(5.0 / 6.0));
  CHECK(s.accepted_precision == doctest::Approx(5.0 / 7.0));
  CHECK(s.accepted_f1 == doctest::Approx(2.0 * (5.0 / 7.0) * (5.0 / 6.0) / (5.0 / 7.0 + 5.0 / 6.0)));
  CHECK(s.accepted_in_vocabulary == doctest::Approx(5.0 / 6.0));
  CHECK(s.rejected_out_of_vocabulary == doctest::Approx(3.0 / 4.0));
  CHECK(s.latency_median_s == doctest::Approx(0.45));
  CHECK(s.latency_p90_s == doctest::Approx(0.8));  // nearest rank: the 9th of 10
  const SpotScore none = EvaluateFile(tags, spots, "other");
  CHECK(none.tags == 0U);
  CHECK(none.accepted_f1 == 0.0);
}

TEST_CASE("rejection from new people: the threshold measures how far a person the GNG never saw sits") {
  BECKON_NEEDS_SHARED("msrc12");
  // Two people's spotted segments, the statistics descriptor: each person against a GNG of the
  // other sits farther than the windows from the GNG fitted to both, so the threshold is larger.
  std::vector<std::string> files;
  for (const std::string& f : RecordingFiles(beckon::test::SharedDataDir() + "/msrc12")) {
    if (f.find("_p01.") != std::string::npos || f.find("_p02.") != std::string::npos) files.push_back(f);
  }
  REQUIRE(files.size() >= 8U);
  DatasetOptions options;
  options.joint = JointChoice::Named(Joint::kHandRight);
  options.descriptor.kind = DescriptorKind::kStatistics;
  const Dataset data = SpottedDataset("msrc12", files, options, Follow(), Joint::kHandRight);
  REQUIRE(data.samples.size() >= 50U);
  EngineConfig config;
  config.descriptor = data.descriptor;
  RejectOptions reject;
  reject.quantile = 0.85;
  auto engine = std::make_unique<GngEngine>();
  REQUIRE(engine->Init(config, 1) == Status::kOk);
  const std::optional<float> loo = LeaveOneOutThreshold(*engine, data, 10, 1, reject);
  REQUIRE(loo.has_value());
  reject.leave_one_out = false;
  const float training = PretrainForSpotting(*engine, data, 10, 1, reject);
  CHECK(*loo > 1.2F * training);
  // One person: nobody to leave out.
  Dataset one = data;
  one.samples.erase(std::remove_if(one.samples.begin(), one.samples.end(),
                                   [](const Sample& s) { return s.origin.find("_p02.") != std::string::npos; }),
                    one.samples.end());
  REQUIRE(!one.samples.empty());
  REQUIRE(engine->Init(config, 1) == Status::kOk);
  CHECK(!LeaveOneOutThreshold(*engine, one, 10, 1, reject).has_value());
}

}  // namespace
}  // namespace beckon::host
