// docs/algorithm.md §1: smoothing, acceleration peaks, fill rule, scaling.
#include <doctest/doctest.h>

#include <cmath>

#include "beckon/descriptor.h"
#include "beckon/math.h"
#include "beckon/rng.h"

namespace beckon {
namespace {

// A trajectory that rests, moves at constant speed with sharp turns, and rests again.
// Returns the positions; the speed changes (start, turns, stop) are at the given frames.
struct Leg {
  int frame;        // frame at which the velocity changes
  float turn_deg;   // heading change at that frame (start: 0 from rest)
};

void BuildTrajectory(Window& w, const Leg* legs, int leg_count, int stop_frame, float speed) {
  w.Clear();
  Vec3 p(0.1F, 0.2F, 2.0F);
  float heading = 0.0F;
  bool moving = false;
  int next = 0;
  for (int t = 0; t < static_cast<int>(kWindowFrames); ++t) {
    w.Push(p);
    if (next < leg_count && t == legs[next].frame) {
      if (moving) heading += legs[next].turn_deg * kPi / 180.0F;
      moving = true;
      ++next;
    }
    if (t == stop_frame) moving = false;
    if (moving) {
      p.x() += speed * std::cos(heading);
      p.y() += speed * std::sin(heading);
    }
  }
}

TEST_CASE("smoothing: impulse response is 1 4 6 4 1 over 16") {
  float x[21] = {};
  x[10] = 1.0F;
  GaussianSmoothInPlace(x, 21, 1);
  CHECK(x[8] == 1.0F / 16.0F);
  CHECK(x[9] == 4.0F / 16.0F);
  CHECK(x[10] == 6.0F / 16.0F);
  CHECK(x[11] == 4.0F / 16.0F);
  CHECK(x[12] == 1.0F / 16.0F);
  float rest = 0.0F;
  for (int t = 0; t < 21; ++t) rest += (t >= 8 && t <= 12) ? 0.0F : std::fabs(x[t]);
  CHECK(rest == 0.0F);
}

TEST_CASE("smoothing: clamped ends replicate the edge samples") {
  // A step at the start: padding repeats x[0] = 1 twice.
  float x[10] = {1.0F, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  GaussianSmoothInPlace(x, 10, 1);
  CHECK(x[0] == 11.0F / 16.0F);  // (1 + 4*1 + 6*1 + 4*0 + 0) / 16
  CHECK(x[1] == 5.0F / 16.0F);   // (1 + 4*1 + 6*0 + ...) / 16
  CHECK(x[2] == 1.0F / 16.0F);
  CHECK(x[3] == 0.0F);
  // A constant signal is unchanged everywhere, ends included (zero padding would not be).
  float c[7] = {2, 2, 2, 2, 2, 2, 2};
  GaussianSmoothInPlace(c, 7, 1);
  for (float v : c) CHECK(v == 2.0F);
  // Stride: only every third value is touched.
  float s[9] = {0, 9, 9, 1, 9, 9, 0, 9, 9};
  GaussianSmoothInPlace(s, 3, 3);
  CHECK(s[1] == 9.0F);
  CHECK(s[4] == 9.0F);
  CHECK(s[3] == 6.0F / 16.0F);
}

TEST_CASE("smoothing: equals a direct clamped convolution at every length") {
  static float x[kWindowFrames * 3];
  static float expected[kWindowFrames * 3];
  Rng rng(17);
  for (std::size_t n : {1U, 2U, 3U, 4U, 5U, 6U, 7U, 8U, 9U, 10U, 11U, 12U, 13U, 37U, 149U, 150U}) {
    CAPTURE(n);
    for (std::size_t i = 0; i < 3 * n; ++i) x[i] = rng.Uniform(-1.0F, 1.0F);
    auto at = [&](long t) { return x[3 * static_cast<std::size_t>(t < 0 ? 0 : t > static_cast<long>(n) - 1 ? static_cast<long>(n) - 1 : t) + 1]; };
    for (long t = 0; t < static_cast<long>(n); ++t) {
      expected[t] = (at(t - 2) + 4.0F * at(t - 1) + 6.0F * at(t) + 4.0F * at(t + 1) + at(t + 2)) * 0.0625F;
    }
    const float untouched = x[0];
    GaussianSmoothInPlace(x + 1, n, 3);  // the middle of three interleaved axes
    int mismatches = 0;
    for (std::size_t t = 0; t < n; ++t) mismatches += x[3 * t + 1] == expected[t] ? 0 : 1;
    CHECK(mismatches == 0);
    CHECK(x[0] == untouched);  // other axes are left alone
  }
}

TEST_CASE("perona-malik: large K diffuses like the heat equation, small K keeps an edge") {
  float x[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0};
  PeronaMalikInPlace(x, 9, 1, 0.25F, 1e6F);
  CHECK(x[4] == doctest::Approx(0.5F));
  CHECK(x[3] == doctest::Approx(0.25F));
  CHECK(x[5] == doctest::Approx(0.25F));
  float edge[6] = {0, 0, 0, 1, 1, 1};
  PeronaMalikInPlace(edge, 6, 1, 0.25F, 0.01F);  // conductance exp(-(1/0.01)^2) = 0
  CHECK(edge[2] == 0.0F);
  CHECK(edge[3] == 1.0F);
}

TEST_CASE("peaks: the five largest speed changes of a path with known corners, chronological") {
  // start 15 (|dv| = v), turns 35 (120 deg: 1.73 v), 55 (10 deg: 0.17 v), 75 (90: 1.41 v),
  // 95 (150: 1.93 v), 115 (45: 0.77 v), stop 135 (v). The top five: 15 35 75 95 135.
  const Leg legs[] = {{15, 0}, {35, 120}, {55, 10}, {75, 90}, {95, 150}, {115, 45}};
  Window w;
  BuildTrajectory(w, legs, 6, 135, 0.01F);
  REQUIRE(w.full());
  DescriptorConfig config;
  DescriptorScratch scratch{};
  Descriptor raw;
  InstantFrames frames{};
  REQUIRE(ExtractInstants(w, config, scratch, &raw, &frames) == Status::kOk);
  const int expected[kInstants] = {15, 35, 75, 95, 135};
  for (std::size_t i = 0; i < kInstants; ++i) {
    // The step after frame f has the new velocity, so a[f] = v_new - v_old peaks at f.
    CHECK(frames.frame[i] == expected[i]);
    CHECK(raw[static_cast<Eigen::Index>(4 * i + 3)] == static_cast<float>(frames.frame[i]));
    // (x, y, z) are the smoothed positions at that frame.
    CHECK(raw[static_cast<Eigen::Index>(4 * i)] == scratch.position[frames.frame[i]][0]);
    CHECK(raw[static_cast<Eigen::Index>(4 * i + 2)] == doctest::Approx(2.0F));
  }
}

TEST_CASE("peaks: fill rule when fewer than five strict maxima exist") {
  float a[kWindowFrames] = {};
  a[50] = 5.0F;                 // strict maximum
  a[100] = 3.0F;                // plateau: 100 qualifies (A[t] >= A[t+1]), 101 does not
  a[101] = 3.0F;
  a[30] = 1.0F;                 // 31 is a strict maximum, 30 is adjacent to it
  a[31] = 2.0F;
  // Three maxima (31, 50, 100); the fill takes the largest remaining frames that are neither
  // chosen nor adjacent to a chosen one: 101 and 30 are blocked, then all are 0 and the
  // earlier frame wins: 2, then 4 (3 is adjacent to 2).
  const InstantFrames f = SelectInstants(a, kWindowFrames);
  const int expected[kInstants] = {2, 4, 31, 50, 100};
  for (std::size_t i = 0; i < kInstants; ++i) CHECK(f.frame[i] == expected[i]);

  float flat[kWindowFrames] = {};
  const InstantFrames g = SelectInstants(flat, kWindowFrames);
  const int expected_flat[kInstants] = {2, 4, 6, 8, 10};
  for (std::size_t i = 0; i < kInstants; ++i) CHECK(g.frame[i] == expected_flat[i]);
}

TEST_CASE("peaks: frames touched by padding are never chosen, and ties go to the earlier frame") {
  float a[kWindowFrames] = {};
  a[1] = 100.0F;    // excluded: t < 2
  a[148] = 100.0F;  // excluded: t > 147
  for (int t : {20, 40, 60, 80, 100, 120}) a[t] = 7.0F;  // six equal maxima: the first five win
  const InstantFrames f = SelectInstants(a, kWindowFrames);
  const int expected[kInstants] = {20, 40, 60, 80, 100};
  for (std::size_t i = 0; i < kInstants; ++i) CHECK(f.frame[i] == expected[i]);
}

TEST_CASE("peaks: the extractor chooses what SelectInstants chooses from the A[t] of its smoothed positions") {
  // The extractor computes A[t] where it compares it (no array); the array version of steps
  // 3-4 here, from the positions it leaves in the scratch, must give the same frames, the
  // main pass and the fill rule alike (a straight leg and a still window have fewer than
  // five strict maxima).
  const Leg many[] = {{15, 0}, {35, 120}, {55, 10}, {75, 90}, {95, 150}, {115, 45}};
  const Leg few[] = {{40, 0}};
  static Window w;
  static DescriptorScratch scratch{};
  bool fill_seen = false;
  for (int shape = 0; shape < 3; ++shape) {
    if (shape == 0) BuildTrajectory(w, many, 6, 135, 0.01F);
    if (shape == 1) BuildTrajectory(w, few, 1, 100, 0.01F);
    if (shape == 2) {
      w.Clear();
      for (std::size_t t = 0; t < kWindowFrames; ++t) w.Push(Vec3(0.3F, -0.2F, 2.1F));
    }
    REQUIRE(w.full());
    Descriptor raw = Descriptor::Zero();
    InstantFrames frames{};
    REQUIRE(ExtractInstants(w, DescriptorConfig{}, scratch, &raw, &frames) == Status::kOk);
    float accel[kWindowFrames] = {};
    for (std::size_t t = 1; t + 1 < kWindowFrames; ++t) {
      float sum = 0.0F;
      for (std::size_t a = 0; a < 3; ++a) {
        const float acc = scratch.position[t + 1][a] - 2.0F * scratch.position[t][a] + scratch.position[t - 1][a];
        sum += acc * acc;
      }
      accel[t] = std::sqrt(sum);
    }
    std::size_t maxima = 0;
    for (std::size_t t = 2; t + 2 < kWindowFrames; ++t) maxima += (accel[t] > accel[t - 1] && accel[t] >= accel[t + 1]) ? 1U : 0U;
    fill_seen = fill_seen || maxima < kInstants;
    const InstantFrames expected = SelectInstants(accel, kWindowFrames);
    for (std::size_t i = 0; i < kInstants; ++i) {
      CHECK(frames.frame[i] == expected.frame[i]);
      CHECK(raw[static_cast<Eigen::Index>(4 * i + 1)] == scratch.position[expected.frame[i]][1]);
    }
  }
  CHECK(fill_seen);
}

TEST_CASE("descriptor: a window that is not full is refused") {
  Window w;
  for (int t = 0; t < 149; ++t) w.Push(Vec3(0.0F, 0.0F, static_cast<float>(t)));
  DescriptorConfig config;
  DescriptorScratch scratch{};
  Descriptor raw = Descriptor::Constant(-7.0F);
  CHECK(ExtractInstants(w, config, scratch, &raw) == Status::kWindowNotFull);
  CHECK(raw == Descriptor::Constant(-7.0F));
}

TEST_CASE("scaling: pooled and per-axis ranges from an accumulator, then 0..1") {
  Descriptor a = Descriptor::Zero();
  Descriptor b = Descriptor::Zero();
  for (int i = 0; i < 5; ++i) {
    a.segment<4>(4 * i) << -1.0F, 0.0F, 2.0F, 10.0F;
    b.segment<4>(4 * i) << 1.0F, 0.5F, 3.0F, 110.0F;
  }
  ScalingAccumulator acc;
  acc.Add(a);
  acc.Add(b);
  ScalingRanges pooled;
  REQUIRE(acc.Ranges(Scaling::kPooled, &pooled) == Status::kOk);
  for (int ax = 0; ax < 3; ++ax) {
    CHECK(pooled.coord_min[ax] == -1.0F);
    CHECK(pooled.coord_max[ax] == 3.0F);
  }
  CHECK(pooled.frame_min == 10.0F);
  CHECK(pooled.frame_max == 110.0F);
  DescriptorConfig config;
  config.ranges = pooled;
  const Descriptor s = ScaleDescriptor(b, config);
  CHECK(s[0] == 0.5F);    // (1 - -1) / 4
  CHECK(s[1] == 0.375F);  // (0.5 - -1) / 4
  CHECK(s[2] == 1.0F);
  CHECK(s[3] == 1.0F);    // (110 - 10) / 100

  ScalingRanges per_axis;
  REQUIRE(acc.Ranges(Scaling::kPerAxis, &per_axis) == Status::kOk);
  CHECK(per_axis.coord_min[1] == 0.0F);
  CHECK(per_axis.coord_max[1] == 0.5F);
  config.ranges = per_axis;
  const Descriptor t = ScaleDescriptor(a, config);
  for (int k = 0; k < 20; ++k) CHECK(t[k] == 0.0F);

  ScalingAccumulator empty;
  ScalingRanges untouched;
  CHECK(empty.Ranges(Scaling::kPooled, &untouched) == Status::kInvalidConfig);
  DescriptorConfig bad;
  bad.ranges.coord_max[2] = bad.ranges.coord_min[2];
  CHECK(bad.Validate() == Status::kInvalidConfig);
}


TEST_CASE("perona-malik: K is the median |gradient| of the values") {
  float buf[8];
  const float odd[] = {0.0F, 1.0F, 3.0F, 3.0F, 7.0F};  // |gradients| 1 2 0 4: the upper median, 2
  CHECK(MedianAbsGradient(odd, 5, 1, buf) == 2.0F);
  const float even[] = {5.0F, 3.0F, 4.0F, 8.0F};  // 2 1 4: 2
  CHECK(MedianAbsGradient(even, 4, 1, buf) == 2.0F);
  // Strided (one axis of (x, y, z) rows): x = 0, 10, 10.5, 20 -> 10 0.5 9.5: 9.5.
  const float rows[] = {0.0F, 99.0F, 99.0F, 10.0F, -9.0F, 0.0F, 10.5F, 1.0F, 1.0F, 20.0F, 0.0F, 0.0F};
  CHECK(MedianAbsGradient(rows, 4, 3, buf) == 9.5F);
  const float one[] = {3.0F};
  CHECK(MedianAbsGradient(one, 1, 1, buf) == 0.0F);
}

// The steps of docs/algorithm.md §1 written out from the building blocks tested above, one axis
// at a time (stride 1, not the extractor's rows): the expected raw descriptor of a window.
Descriptor WrittenOutDescriptor(const Window& w, const DescriptorConfig& c) {
  constexpr std::size_t n = kWindowFrames;
  static float axis[3][n];  // static: the target test's stack is small
  static float accel[n];
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t t = 0; t < n; ++t) axis[a][t] = w.at(t)[static_cast<Eigen::Index>(a)];
    GaussianSmoothInPlace(axis[a], n, 1);  // step 1
    if (c.evolution == Evolution::kLinear) {  // step 2: evolution_steps more passes
      for (int k = 0; k < c.evolution_steps; ++k) GaussianSmoothInPlace(axis[a], n, 1);
    } else {  // or Perona-Malik with K from the smoothed axis
      const float k_edge = MedianAbsGradient(axis[a], n, 1, accel);
      for (int k = 0; k < c.evolution_steps; ++k) PeronaMalikInPlace(axis[a], n, 1, c.pm_lambda, k_edge);
    }
  }
  accel[0] = accel[n - 1] = 0.0F;
  for (std::size_t t = 1; t + 1 < n; ++t) {  // steps 3-4
    float sum = 0.0F;
    for (std::size_t a = 0; a < 3; ++a) {
      const float acc = axis[a][t + 1] - 2.0F * axis[a][t] + axis[a][t - 1];
      sum += acc * acc;
    }
    accel[t] = std::sqrt(sum);
  }
  const InstantFrames f = SelectInstants(accel, n);  // steps 5-7
  Descriptor d;
  for (std::size_t i = 0; i < kInstants; ++i) {
    for (std::size_t a = 0; a < 3; ++a) d[static_cast<Eigen::Index>(4 * i + a)] = axis[a][f.frame[i]];
    d[static_cast<Eigen::Index>(4 * i + 3)] = static_cast<float>(f.frame[i]);
  }
  return d;
}

TEST_CASE("descriptor: evolution_steps and Perona-Malik reach the extractor as the written-out pipeline") {
  const Leg legs[] = {{15, 0}, {35, 120}, {55, 10}, {75, 90}, {95, 150}, {115, 45}};
  static Window w;
  BuildTrajectory(w, legs, 6, 135, 0.01F);
  static DescriptorScratch scratch{};
  const auto extract = [&](const DescriptorConfig& c) {
    Descriptor raw = Descriptor::Zero();
    REQUIRE(ExtractInstants(w, c, scratch, &raw) == Status::kOk);
    return raw;
  };
  const auto same = [](const Descriptor& a, const Descriptor& b) { return (a - b).cwiseAbs().maxCoeff() < 1e-6F; };
  DescriptorConfig linear0;
  linear0.evolution_steps = 0;
  DescriptorConfig linear1;
  linear1.evolution_steps = 1;
  DescriptorConfig linear7;  // the paper's 7
  DescriptorConfig pm;
  pm.evolution = Evolution::kPeronaMalik;
  DescriptorConfig pm_half = pm;
  pm_half.pm_lambda = 0.125F;
  for (const DescriptorConfig& c : {linear0, linear1, linear7, pm, pm_half}) {
    CAPTURE(static_cast<int>(c.evolution));
    CAPTURE(static_cast<int>(c.evolution_steps));
    CHECK(same(extract(c), WrittenOutDescriptor(w, c)));
  }
  // ...and each setting matters: more passes smooth more, Perona-Malik is not the linear pass.
  CHECK_FALSE(same(extract(linear0), extract(linear1)));
  CHECK_FALSE(same(extract(linear1), extract(linear7)));
  CHECK_FALSE(same(extract(linear7), extract(pm)));
  CHECK_FALSE(same(extract(pm), extract(pm_half)));
}

}  // namespace
}  // namespace beckon
