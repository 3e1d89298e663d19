// Datasets (docs/algorithm.md §9): gesture mapping, recorded windows -> descriptors, the ideal
// dataset, the stratified split.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "datasets/dataset.h"
#include "temp_dir.h"

namespace beckon::host {
namespace {

const std::string kFixtures = std::string(BECKON_SOURCE_DIR) + "/tests/data/streams";

TEST_CASE("dataset: the default gesture map and a JSON override") {
  const GestureMap m = GestureMap::Defaults();
  CHECK(m.Lookup("G3") == Gesture::kGoAway);
  CHECK(m.Lookup("push  right") == Gesture::kGoAway);
  CHECK(m.Lookup("Beat both") == Gesture::kComeCloser);
  CHECK(m.Lookup("G6") == Gesture::kStop);
  CHECK(m.Lookup("Ges04_comehere") == Gesture::kComeCloser);
  CHECK(m.Lookup("come_closer") == Gesture::kComeCloser);
  CHECK_FALSE(m.Lookup("G7").has_value());

  const beckon::test::TempDir dir;
  const std::string good = dir.Write("map.json", R"({"gestures": {"G3": "stop", "Wave": "go_away"}})");
  const GestureMap o = GestureMap::FromJsonFile(good);
  CHECK(o.Lookup("G3") == Gesture::kStop);
  CHECK(o.Lookup("wave") == Gesture::kGoAway);
  CHECK(o.Lookup("G11") == Gesture::kComeCloser);  // defaults stay
  const std::string bad = dir.Write("bad.json", R"({"gestures": {"G3": "sit"}})");
  CHECK_THROWS_WITH_AS(GestureMap::FromJsonFile(bad), doctest::Contains("G3"), std::runtime_error);
  const std::string broken = dir.Write("broken.json", "{ not json");
  CHECK_THROWS_WITH_AS(GestureMap::FromJsonFile(broken), doctest::Contains("not valid JSON"), std::runtime_error);
}

TEST_CASE("dataset: recorded MSRC-12 fixtures become scaled descriptors of known gestures") {
  const Dataset d = LoadRecorded(kFixtures, DatasetOptions{});
  REQUIRE(!d.samples.empty());
  // Fixtures: P2_2_3_p05 (G3 push right -> go away) and P2_2_11_p05 (G11 -> come closer).
  CHECK(d.CountOf(Gesture::kGoAway) == 10);
  CHECK(d.CountOf(Gesture::kComeCloser) > 0);
  CHECK(d.CountOf(Gesture::kStop) == 0);
  // Pooled scaling: every scaled field lies in [0, 1] and the extremes are reached.
  float lo = 1.0F;
  float hi = 0.0F;
  for (const Sample& s : d.samples) {
    for (Eigen::Index k = 0; k < s.scaled.size(); ++k) {
      CHECK(s.scaled[k] >= 0.0F);
      CHECK(s.scaled[k] <= 1.0F);
      lo = std::min(lo, s.scaled[k]);
      hi = std::max(hi, s.scaled[k]);
    }
    // Frames are chronological.
    for (int i = 1; i < 5; ++i) CHECK(s.raw[4 * i + 3] >= s.raw[4 * (i - 1) + 3]);
  }
  CHECK(lo == 0.0F);
  CHECK(hi == 1.0F);
  CHECK(d.descriptor.ranges.coord_min[0] == d.descriptor.ranges.coord_min[2]);  // pooled
  DatasetOptions per_axis;
  per_axis.scaling = Scaling::kPerAxis;
  const Dataset p = LoadRecorded(kFixtures, per_axis);
  CHECK(p.descriptor.ranges.coord_min[0] != p.descriptor.ranges.coord_min[2]);
  CHECK_THROWS_AS(LoadRecorded(kFixtures + "/nope", DatasetOptions{}), std::runtime_error);
}

TEST_CASE("dataset: the ideal dataset is 250 noisy copies of each type's medoid") {
  const Dataset takes = LoadRecorded(BundledLabanDir(), DatasetOptions{});
  REQUIRE(takes.samples.size() == 3);
  const Dataset ideal = MakeIdeal(takes, DatasetOptions{}, 7);
  CHECK(ideal.samples.size() == 750);
  for (std::size_t g = 0; g < kPaperGestures; ++g) {
    const auto gesture = static_cast<Gesture>(g);
    CHECK(ideal.CountOf(gesture) == 250);
    const Descriptor exemplar = Medoid(takes, gesture);
    for (const Sample& s : ideal.samples) {
      if (s.type != gesture) continue;
      for (Eigen::Index k = 0; k < s.raw.size(); ++k) {
        CHECK(std::fabs(s.raw[k] - exemplar[k]) <= 0.0500001F * std::fabs(exemplar[k]));
      }
    }
  }
  // Same seed, same data; another seed differs.
  CHECK(MakeIdeal(takes, DatasetOptions{}, 7).samples[5].raw == ideal.samples[5].raw);
  CHECK(MakeIdeal(takes, DatasetOptions{}, 8).samples[5].raw != ideal.samples[5].raw);
}

TEST_CASE("dataset: the ideal dataset is scaled by the source's ranges, or by the source's and the copies'") {
  const Dataset takes = LoadRecorded(BundledLabanDir(), DatasetOptions{});
  const ScalingRanges& real = takes.descriptor.ranges;
  const Dataset spec = MakeIdeal(takes, DatasetOptions{}, 7);
  CHECK(spec.descriptor.ranges.frame_min == real.frame_min);
  CHECK(spec.descriptor.ranges.frame_max == real.frame_max);
  for (int a = 0; a < 3; ++a) {
    CHECK(spec.descriptor.ranges.coord_min[a] == real.coord_min[a]);
    CHECK(spec.descriptor.ranges.coord_max[a] == real.coord_max[a]);
  }
  // The noise reaches beyond the three takes, so some scaled copy leaves [0, 1].
  bool beyond = false;
  for (const Sample& s : spec.samples) beyond = beyond || s.scaled.minCoeff() < 0.0F || s.scaled.maxCoeff() > 1.0F;
  CHECK(beyond);

  DatasetOptions wide;
  wide.ideal_scaling = IdealScaling::kSourceAndCopies;
  const Dataset both = MakeIdeal(takes, wide, 7);
  CHECK(both.samples[5].raw == spec.samples[5].raw);  // the same copies, scaled otherwise
  CHECK(both.descriptor.ranges.frame_max > real.frame_max);
  for (const Sample& s : both.samples) {
    CHECK(s.scaled.minCoeff() >= 0.0F);
    CHECK(s.scaled.maxCoeff() <= 1.0F);
  }
}

TEST_CASE("dataset: the stratified split takes 40 percent of every type, disjoint and complete") {
  const Dataset takes = LoadRecorded(BundledLabanDir(), DatasetOptions{});
  const Dataset ideal = MakeIdeal(takes, DatasetOptions{}, 1);
  Rng rng(3);
  const Split s = StratifiedSplit(ideal, 0.4, rng);
  CHECK(s.pretrain.size() == 300);
  CHECK(s.learn.size() == 450);
  std::set<std::size_t> all(s.pretrain.begin(), s.pretrain.end());
  all.insert(s.learn.begin(), s.learn.end());
  CHECK(all.size() == 750);
  for (std::size_t g = 0; g < kPaperGestures; ++g) {
    const auto n = std::count_if(s.pretrain.begin(), s.pretrain.end(),
                                 [&](std::size_t i) { return ideal.samples[i].type == static_cast<Gesture>(g); });
    CHECK(n == 100);
  }
  Rng again(3);
  CHECK(StratifiedSplit(ideal, 0.4, again).pretrain == s.pretrain);
}

}  // namespace
}  // namespace beckon::host
