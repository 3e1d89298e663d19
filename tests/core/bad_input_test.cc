// Bad input everywhere (issue 5): NaN, +-Inf, absurd coordinates, untracked (all-zero)
// frames, rewards out of place, descriptors that scale to Inf. Each is refused with its own
// status, and the learned model (the CRC-32 of its model image) and every byte of the engine
// are as they were. Host and target.
#include <doctest/doctest.h>

#include <climits>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "test_support.h"

namespace beckon {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kMax = std::numeric_limits<float>::max();
constexpr float kDenormal = std::numeric_limits<float>::denorm_min();

template <class E>
using ModelOf = typename std::remove_cv<typename std::remove_reference<decltype(std::declval<E>().model())>::type>::type;

template <class E>
class Watch {
 public:
  explicit Watch(const E& e) : e_(e) {}
  void Take() {
    std::memcpy(bytes_, &e_, sizeof(E));
    std::memcpy(window_, &e_.window(), sizeof(Window));
    std::memcpy(pending_, &e_.pending(), sizeof(Decision));
    has_pending_ = e_.has_pending();
    hash_ = Hash();
  }
  // The model image's CRC and every byte of the engine are unchanged.
  bool Same() const { return Hash() == hash_ && std::memcmp(bytes_, &e_, sizeof(E)) == 0; }
  // The same, but the descriptor scratch (working memory that Decide fills before it knows
  // whether the result is usable) may differ: model image, window, pending decision.
  bool SameState() const {
    return Hash() == hash_ && std::memcmp(window_, &e_.window(), sizeof(Window)) == 0 &&
           has_pending_ == e_.has_pending() && std::memcmp(pending_, &e_.pending(), sizeof(Decision)) == 0;
  }

 private:
  std::uint32_t Hash() const {
    static std::uint8_t image[ModelImageCapacity<ModelOf<E>>()];
    std::size_t n = 0;
    REQUIRE(SaveModelImage(e_, image, sizeof image, &n) == Status::kOk);
    return Crc32(image, n);
  }

  const E& e_;
  unsigned char bytes_[sizeof(E)];
  unsigned char window_[sizeof(Window)];
  unsigned char pending_[sizeof(Decision)];
  bool has_pending_ = false;
  std::uint32_t hash_ = 0;
};

template <class E>
void Teach(E& e, int n) {
  Rng rng(12);
  Descriptor ex[3];
  for (auto& x : ex) x = test::UniformDescriptor(rng);
  for (int i = 0; i < n; ++i) {
    const auto g = static_cast<std::size_t>(i % 3);
    (void)e.Pretrain(test::ClusteredDescriptor(rng, ex, g));
    (void)test::TeachOnce(e, test::ClusteredDescriptor(rng, ex, g), kTableIGoals[g]);
  }
}

// Every bad frame, descriptor and reward against an engine with a learned model, a window
// and (when has_decision) a pending decision.
template <class E>
int BadCalls(E& e, Watch<E>& w) {
  int bad = 0;
  auto expect = [&](Status got, Status want) {
    if (got != want || !w.Same()) ++bad;
  };
  const float coords[] = {kNan, -kNan, kInf, -kInf};
  for (int a = 0; a < 3; ++a) {
    for (float v : coords) {
      Vec3 p(0.1F, 0.2F, 2.0F);
      p[a] = v;
      expect(e.PushFrame(p), Status::kNonFiniteInput);
    }
    for (float v : {kMax, -kMax, 1e30F, 20.001F, -20.001F, 1e6F}) {
      Vec3 p(0.1F, 0.2F, 2.0F);
      p[a] = v;
      expect(e.PushFrame(p), Status::kInputOutOfRange);
    }
  }
  // NaN beats out of range: the first check that fails is reported.
  expect(e.PushFrame(Vec3(1e9F, kNan, 0.0F)), Status::kNonFiniteInput);
  // Untracked: all three exactly zero (either sign); not the same as tiny.
  expect(e.PushFrame(Vec3(0.0F, 0.0F, 0.0F)), Status::kUntrackedFrame);
  expect(e.PushFrame(Vec3(-0.0F, 0.0F, -0.0F)), Status::kUntrackedFrame);

  for (int k = 0; k < static_cast<int>(kDescriptorDim); ++k) {
    for (float v : coords) {
      Descriptor x = Descriptor::Constant(0.5F);
      x[k] = v;
      Decision d;
      expect(e.DecideOn(x, &d), Status::kNonFiniteInput);
      expect(e.Pretrain(x), Status::kNonFiniteInput);
    }
    for (float v : {kMax, -1e7F, 1000.5F}) {
      Descriptor x = Descriptor::Constant(0.5F);
      x[k] = v;
      expect(e.DecideOn(x, nullptr), Status::kInputOutOfRange);
      expect(e.Pretrain(x), Status::kInputOutOfRange);
    }
  }
  for (int r : {2, -2, 3, 100, -100, 127, -128}) {  // int8 values outside the enum, and kUnset
    expect(e.Reward(static_cast<Reward>(r)), e.has_pending() ? Status::kRewardOutOfRange : Status::kNoPendingDecision);
  }
  // Invalid configs change nothing either.
  EngineConfig c = e.config();
  c.max_abs_coordinate_m = kNan;
  expect(e.Init(c, 1), Status::kInvalidConfig);
  c = e.config();
  c.descriptor.ranges.coord_min[2] = kInf;
  expect(e.Init(c, 1), Status::kInvalidConfig);
  c = e.config();
  c.gng.max_age = 0;
  expect(e.Init(c, 1), Status::kInvalidConfig);
  c = e.config();
  c.learner.knn_k[1] = 0;
  expect(e.Init(c, 1), Status::kInvalidConfig);
  c = e.config();
  c.learner.radius = static_cast<Radius>(9);
  expect(e.Init(c, 1), Status::kInvalidConfig);
  return bad;
}

static GngEngine g_gng;
static KnnEngine g_knn;
static Watch<GngEngine> g_gng_watch(g_gng);
static Watch<KnnEngine> g_knn_watch(g_knn);

template <class E>
struct Statics;
template <>
struct Statics<GngEngine> {
  static GngEngine& engine() { return g_gng; }
  static Watch<GngEngine>& watch() { return g_gng_watch; }
};
template <>
struct Statics<KnnEngine> {
  static KnnEngine& engine() { return g_knn; }
  static Watch<KnnEngine>& watch() { return g_knn_watch; }
};

TEST_CASE_TEMPLATE("bad input: refused with its own status, model hash and engine bytes unchanged", E, GngEngine,
                   KnnEngine) {
  E& e = Statics<E>::engine();
  Watch<E>& w = Statics<E>::watch();
  REQUIRE(e.Init(test::UnitEngineConfig(), 8) == Status::kOk);
  // Empty: no window, no model (kNN), no decision.
  w.Take();
  Decision d;
  CHECK(e.Decide(&d) == Status::kWindowNotFull);
  CHECK(e.Reward(Reward::kDone) == Status::kNoPendingDecision);
  if (std::is_same<E, KnnEngine>::value) CHECK(e.DecideOn(Descriptor::Constant(0.5F), &d) == Status::kEmptyModel);
  CHECK(w.Same());
  CHECK(BadCalls(e, w) == 0);

  // Learned, part of a window, no pending decision.
  Teach(e, 60);
  for (int t = 0; t < 40; ++t) REQUIRE(e.PushFrame(Vec3(0.3F, 0.1F * static_cast<float>(t % 5), 0.5F)) == Status::kOk);
  w.Take();
  CHECK(e.Decide(&d) == Status::kWindowNotFull);
  CHECK(e.Reward(Reward::kGood) == Status::kNoPendingDecision);
  CHECK(w.Same());
  CHECK(BadCalls(e, w) == 0);

  // A pending decision: every bad reward leaves it pending; the good one is then accepted.
  REQUIRE(e.DecideOn(Descriptor::Constant(0.4F), &d) == Status::kOk);
  w.Take();
  CHECK(BadCalls(e, w) == 0);
  CHECK(e.has_pending());
  CHECK(e.Reward(Reward::kBad) == Status::kOk);
  w.Take();
  CHECK(e.Reward(Reward::kBad) == Status::kNoPendingDecision);  // rewarded twice
  CHECK(w.Same());
  // A decision dropped by Pretrain cannot be rewarded.
  REQUIRE(e.DecideOn(Descriptor::Constant(0.6F), &d) == Status::kOk);
  const Status pre = e.Pretrain(Descriptor::Constant(0.61F));
  CHECK((pre == Status::kOk || pre == Status::kCapacityExhausted));
  if (pre == Status::kOk) {
    w.Take();
    CHECK(e.Reward(Reward::kGood) == Status::kNoPendingDecision);
    CHECK(w.Same());
  }

  // Legal oddities are accepted: denormals, exactly the bound, negative zero next to a value.
  CHECK(e.PushFrame(Vec3(kDenormal, 0.0F, 0.0F)) == Status::kOk);
  CHECK(e.PushFrame(Vec3(20.0F, -20.0F, -0.0F)) == Status::kOk);
  CHECK(e.DecideOn(Descriptor::Constant(1000.0F), &d) == Status::kOk);
  CHECK(e.Reward(Reward::kDone) == Status::kOk);
}

TEST_CASE("bad input: a full window whose descriptor scales to Inf or beyond the bound is refused") {
  GngEngine& e = g_gng;
  EngineConfig c = test::UnitEngineConfig();
  for (int a = 0; a < 3; ++a) {
    c.descriptor.ranges.coord_min[a] = 0.0F;
    c.descriptor.ranges.coord_max[a] = 1e-39F;  // valid (max > min) but absurd
  }
  REQUIRE(e.Init(c, 4) == Status::kOk);
  Teach(e, 10);
  for (int t = 0; t < 150; ++t) {
    const float u = static_cast<float>(t) / 149.0F;
    REQUIRE(e.PushFrame(Vec3(0.2F * u, 0.1F + 0.05F * u * u, 2.0F)) == Status::kOk);
  }
  Watch<GngEngine>& w = g_gng_watch;
  Decision d;
  REQUIRE(e.DecideOn(Descriptor::Constant(0.4F), &d) == Status::kOk);  // pending: a refusal keeps it
  w.Take();
  CHECK(e.Decide(&d) == Status::kNonFiniteInput);  // 2 m / 1e-39 m = Inf
  CHECK(e.PretrainOnWindow() == Status::kNonFiniteInput);
  CHECK(w.SameState());
  CHECK(e.has_pending());
  c.descriptor.ranges.coord_max[0] = c.descriptor.ranges.coord_max[1] = c.descriptor.ranges.coord_max[2] = 1e-3F;
  REQUIRE(e.Init(c, 4) == Status::kOk);
  for (int t = 0; t < 150; ++t) REQUIRE(e.PushFrame(Vec3(0.01F * static_cast<float>(t % 7), 0.1F, 2.0F)) == Status::kOk);
  w.Take();
  CHECK(e.Decide(&d) == Status::kInputOutOfRange);  // 2000 > max_abs_descriptor
  CHECK(e.PretrainOnWindow() == Status::kInputOutOfRange);
  CHECK(w.SameState());
  CHECK_FALSE(e.has_pending());
}

}  // namespace
}  // namespace beckon
