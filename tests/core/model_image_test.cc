// The model image (model_image.h): bit-exact round trips, identical continuation, and every
// corruption rejected with the engine untouched. Runs on the host and on the target: CHECK
// only, all state in statics, no heap, no files.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/teacher.h"
#include "data/model_image_v1.h"
#include "data/model_image_v2.h"
#include "data/model_image_v3.h"
#include "data/model_image_v4.h"
#include "test_support.h"

namespace beckon {
namespace {

// Offsets of the version 6 layout (model_image.h), spelled out independently of the code:
// header 20, config 278 (version 5's 117, the descriptor kind, 40 floats of feature scaling), PRNG 16; GNG: inputs 4, count 2, clock 4, slots of 2 + 80 + 4 + 12
// + 4 (step) + 1 (search) + 4 (stamp) + 2 (tried) + 8 (region); kNN: count 2, clock 4,
// entries of 1 + 80 + 12 + 19; then the rejection section (flag 1, threshold 4) and the CRC (4).
constexpr std::size_t kRngAt = 298;
constexpr std::size_t kModelAt = 314;
constexpr std::size_t kSlotBytes = 117;
constexpr std::uint8_t kWholeWorldBytes[8] = {0x01, 0x80, 0xFF, 0x7F, 0x01, 0x80, 0xFF, 0x7F};  // -32767, 32767 twice
std::size_t SlotAt(std::size_t i) { return kModelAt + 10 + i * kSlotBytes; }
template <std::size_t kCap>
std::size_t AgesAt() {
  return kModelAt + 10 + kCap * kSlotBytes;
}
std::size_t KnnEntryAt(std::size_t i) { return kModelAt + 6 + i * 112; }
std::size_t RejectionAt(std::size_t size) { return size - 4 - 5; }

template <class M>
struct IsKnn : std::false_type {};
template <std::size_t kCap>
struct IsKnn<KnnModel<kCap>> : std::true_type {};

EngineConfig ImageConfig() {
  EngineConfig c = test::UnitEngineConfig();
  c.gng.lambda = 10;  // grow quickly: capacity 100 ends with live and dead slots
  c.gng.max_age = 20;
  c.learner.init_heading = InitHeading::kRandom;  // fresh nodes draw from the PRNG
  return c;
}

template <class Model>
struct Fixture {
  Engine<Model> a;
  Engine<Model> b;
  std::uint8_t image[ModelImageCapacity<Model>()];
  std::uint8_t again[ModelImageCapacity<Model>()];
  std::uint8_t work[ModelImageCapacity<Model>() + 8];
  unsigned char snapshot[sizeof(Engine<Model>)];
  std::size_t size = 0;

  void Snapshot() { std::memcpy(snapshot, &b, sizeof b); }
  bool Unchanged() const { return std::memcmp(snapshot, &b, sizeof b) == 0; }
};

template <class Model>
Fixture<Model>& GetFixture() {
  static Fixture<Model> f;
  return f;
}

// Pretraining and goal teaching on three clusters (data from its own PRNG).
template <class E>
void Train(E& e, std::uint64_t data_seed, int pretrain, int teach) {
  Rng rng(data_seed);
  Descriptor exemplars[3];
  for (auto& x : exemplars) x = test::UniformDescriptor(rng);
  for (int i = 0; i < pretrain; ++i) {
    const Status s = e.Pretrain(test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3)));
    CHECK((s == Status::kOk || s == Status::kCapacityExhausted));
  }
  for (int i = 0; i < teach; ++i) {
    const auto g = static_cast<std::size_t>(i % 3);
    (void)test::TeachOnce(e, test::ClusteredDescriptor(rng, exemplars, g), kTableIGoals[g]);
  }
}

// The same calls on two engines; every decision must match bit for bit.
template <class E>
int DivergentSteps(E& x, E& y, std::uint64_t data_seed, int steps) {
  Rng rng(data_seed);
  Descriptor exemplars[3];
  for (auto& d : exemplars) d = test::UniformDescriptor(rng);
  int bad = 0;
  for (int i = 0; i < steps; ++i) {
    const auto g = static_cast<std::size_t>(i % 3);
    const Descriptor xi = test::ClusteredDescriptor(rng, exemplars, g);
    if (i % 7 == 3) {
      const Status sx = x.Pretrain(xi);
      bad += sx == y.Pretrain(xi) ? 0 : 1;
      continue;
    }
    Decision dx;
    Decision dy;
    const Status sx = x.DecideOn(xi, &dx);
    const Status sy = y.DecideOn(xi, &dy);
    bad += sx == sy ? 0 : 1;
    if (sx != Status::kOk) continue;
    bad += std::memcmp(&dx, &dy, sizeof dx) == 0 ? 0 : 1;
    const Reward r = GoalReward(dx, kTableIGoals[g], x.config().learner.step_len);
    bad += x.Reward(r) == y.Reward(r) ? 0 : 1;
  }
  return bad;
}

void FixCrc(std::uint8_t* image, std::size_t size) {
  const std::uint32_t crc = Crc32(image, size - 4);
  for (int k = 0; k < 4; ++k) image[size - 4 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(crc >> (8 * k));
}

void PutF32(std::uint8_t* p, float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  for (int k = 0; k < 4; ++k) p[k] = static_cast<std::uint8_t>(u >> (8 * k));
}

template <class Model>
void PrepareTrained(Fixture<Model>& f, bool knn) {
  REQUIRE(f.a.Init(ImageConfig(), 11) == Status::kOk);
  Train(f.a, 5, knn ? 150 : 300, 120);
  REQUIRE(f.a.SetRejectionThreshold(0.25F) == Status::kOk);  // the section is part of every check
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
}

TEST_CASE("model image: CRC-32 and the config hash") {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(Crc32(check, sizeof check) == 0xCBF43926U);
  CHECK(Crc32(nullptr, 0) == 0U);
  CHECK(Crc32Update(Crc32Update(0U, check, 4), check + 4, 5) == 0xCBF43926U);

  const EngineConfig base = ImageConfig();
  CHECK(ConfigHash(base) == ConfigHash(ImageConfig()));
  EngineConfig c = base;
  c.learner.reserved = 3;
  CHECK(ConfigHash(c) == ConfigHash(base));
  // Every field that shapes learning changes the hash.
  int unchanged = 0;
  auto differs = [&](const EngineConfig& x) { unchanged += ConfigHash(x) == ConfigHash(base) ? 1 : 0; };
  c = base; c.descriptor.evolution = Evolution::kPeronaMalik; differs(c);
  c = base; c.descriptor.evolution_steps = 3; differs(c);
  c = base; c.descriptor.frame = DescriptorFrame::kBody; differs(c);
  c = base; c.descriptor.pm_lambda = 0.2F; differs(c);
  c = base; c.descriptor.kind = DescriptorKind::kStatistics; differs(c);
#if BECKON_WITH_STATISTICS
  c = base; c.descriptor.features.offset[7] = 0.5F; differs(c);
  c = base; c.descriptor.features.scale[19] = 2.0F; differs(c);
#endif
  c = base; c.descriptor.ranges.coord_min[1] = -0.5F; differs(c);
  c = base; c.descriptor.ranges.coord_max[2] = 2.0F; differs(c);
  c = base; c.descriptor.ranges.frame_max = 140.0F; differs(c);
  c = base; c.gng.eps_b = 0.06F; differs(c);
  c = base; c.gng.eps_n = 0.001F; differs(c);
  c = base; c.gng.lambda = 11; differs(c);
  c = base; c.gng.alpha = 0.4F; differs(c);
  c = base; c.gng.beta = 0.001F; differs(c);
  c = base; c.gng.max_age = 21; differs(c);
  c = base; c.gng.decay = ErrorDecay::kInsertionSteps; differs(c);
  c = base; c.gng.removal = IsolatedRemoval::kAll; differs(c);
  c = base; c.learner.step_len = 0.2F; differs(c);
  c = base; c.learner.delta_max_rad = 0.5F; differs(c);
  c = base; c.learner.radius = Radius::kMedium; differs(c);
  c = base; c.learner.strict_q = true; differs(c);
  c = base; c.learner.retrain_on_miss = true; differs(c);
  c = base; c.learner.init_heading = InitHeading::kZero; differs(c);
  c = base; c.learner.knn_k[2] = 7; differs(c);
  c = base; c.learner.rule = UpdateRule::kMonotone; differs(c);
  c = base; c.learner.spread = Spread::kNeighbours; differs(c);
  c = base; c.learner.search = HeadingSearch::kAlternate; differs(c);
  c = base; c.learner.search = HeadingSearch::kRegion; c.learner.world_half_extent = 1.0F; differs(c);
  c = base; c.learner.region_settle = 0.3F; differs(c);
  c = base; c.learner.region_widen = 8.0F; differs(c);
  c = base; c.learner.medium = MediumRule::kEdgeMean; differs(c);
  c = base; c.learner.step_growth = 2.0F; differs(c);
  c = base; c.learner.step_shrink = 0.5F; differs(c);
  c = base; c.learner.step_min = 0.01F; differs(c);
  c = base; c.learner.step_max = 5.0F; differs(c);
  c = base; c.learner.world_half_extent = kTurtlesimHalfExtent; differs(c);
  c = base; c.max_abs_coordinate_m = 10.0F; differs(c);
  c = base; c.max_abs_descriptor = 100.0F; differs(c);
  CHECK(unchanged == 0);
}

TEST_CASE("model image: the header is little endian, byte by byte") {
  auto& f = GetFixture<GngModel<4>>();
  PrepareTrained(f, false);
  CHECK(f.size == image::GngImageBytes(4));  // saved without a vocabulary: version 6
  CHECK(f.size == ModelImageCapacity<GngModel<4>>() - 1 - kMaxGestures * image::kGestureBytes);
  CHECK(f.size == kModelAt + 10 + 4 * kSlotBytes + 6 + 5 + 4);
  const std::uint8_t head[] = {'B', 'K', 'M', 'I', 6, 0, 1, 20, 4, 0, 0, 0};
  CHECK(std::memcmp(f.image, head, sizeof head) == 0);
  CHECK(f.image[12] == (f.size & 0xFFU));
  CHECK(f.image[13] == (f.size >> 8U));
  const std::uint32_t hash = ConfigHash(f.a.config());
  CHECK(f.image[16] == (hash & 0xFFU));
  CHECK(f.image[19] == (hash >> 24U));
  // The PRNG state, low byte first.
  CHECK(f.image[kRngAt] == (f.a.rng().state() & 0xFFU));
  CHECK(f.image[kRngAt + 7] == (f.a.rng().state() >> 56U));
  EngineConfig read;
  ModelKind kind = ModelKind::kKnn;
  std::uint32_t capacity = 0;
  REQUIRE(ReadModelImageConfig(f.image, f.size, &read, &kind, &capacity) == Status::kOk);
  CHECK(ConfigHash(read) == hash);
  CHECK(kind == ModelKind::kGng);
  CHECK(capacity == 4);
  // The rejection section: flag 1, then 0.25 (0x3E800000), low byte first.
  const std::uint8_t rejection[] = {1, 0x00, 0x00, 0x80, 0x3E};
  CHECK(std::memcmp(f.image + RejectionAt(f.size), rejection, sizeof rejection) == 0);
}

TEST_CASE_TEMPLATE("model image: round trip is bit-exact and decisions continue identically", Model, GngModel<4>,
                   GngModel<100>, KnnModel<4>, KnnModel<100>) {
  auto& f = GetFixture<Model>();
  const bool knn = IsKnn<Model>::value;
  PrepareTrained(f, knn);
  CHECK(f.a.model().size() >= 2);
  // A fresh engine with the same config and another seed, a pending decision and a window.
  REQUIRE(f.b.Init(ImageConfig(), 999) == Status::kOk);
  for (int t = 0; t < 20; ++t) REQUIRE(f.b.PushFrame(Vec3(0.1F, 0.2F, 0.3F + 0.01F * static_cast<float>(t))) == Status::kOk);
  if (!knn) {
    Decision d;
    REQUIRE(f.b.DecideOn(Descriptor::Constant(0.5F), &d) == Status::kOk);
    CHECK(f.b.has_pending());
  }
  REQUIRE(LoadModelImage(f.b, f.image, f.size) == Status::kOk);
  CHECK_FALSE(f.b.has_pending());
  CHECK(f.b.Reward(Reward::kGood) == Status::kNoPendingDecision);
  CHECK(f.b.window().size() == 20);  // the window is not part of the model
  CHECK(f.b.rng().state() == f.a.rng().state());
  CHECK(f.b.model().size() == f.a.model().size());
  if constexpr (!IsKnn<Model>::value) CHECK(test::GngViolations(f.b.model().gng()) == 0);  // adjacency rebuilt
  std::size_t size2 = 0;
  REQUIRE(SaveModelImage(f.b, f.again, sizeof f.again, &size2) == Status::kOk);
  CHECK(size2 == f.size);
  CHECK(std::memcmp(f.image, f.again, f.size) == 0);
  CHECK(f.b.rejection_threshold() == 0.25F);

  CHECK(DivergentSteps(f.a, f.b, 77, 150) == 0);
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
  REQUIRE(SaveModelImage(f.b, f.again, sizeof f.again, &size2) == Status::kOk);
  CHECK(size2 == f.size);
  CHECK(std::memcmp(f.image, f.again, f.size) == 0);
}

// Save reads a const engine through a read-only view (no const_cast): a const engine gives
// only pointers to const; a writable view converts to a read-only one, never back.
static_assert(std::is_same<decltype(image::Access::View(std::declval<const GngEngine&>())), image::ConstModelView>::value,
              "a const engine gives a read-only view");
static_assert(std::is_same<decltype(image::Access::View(std::declval<KnnEngine&>())), image::ModelView>::value,
              "a writable engine gives a writable view");
static_assert(std::is_same<decltype(image::ConstModelView::rng), const Rng*>::value &&
                  std::is_same<decltype(image::ConstModelView::memory), const Descriptor*>::value &&
                  std::is_same<decltype(ConstActionView::pose), const Pose*>::value &&
                  std::is_same<decltype(ConstGngView::weight), const float*>::value,
              "the read-only view writes nothing");
static_assert(std::is_convertible<image::ModelView, image::ConstModelView>::value &&
                  !std::is_convertible<image::ConstModelView, image::ModelView>::value,
              "writable -> read-only only");

TEST_CASE_TEMPLATE("model image: the view of a const engine is the engine's own state, and Save changes nothing", Model,
                   GngModel<4>, KnnModel<4>) {
  static Engine<Model> e;
  static std::uint8_t buffer[ModelImageCapacity<Model>()];
  static unsigned char before[sizeof(Engine<Model>)];
  REQUIRE(e.Init(ImageConfig(), 3) == Status::kOk);
  Train(e, 8, 40, 12);
  const Engine<Model>& ce = e;
  const image::ConstModelView c = image::Access::View(ce);
  const image::ConstModelView w = image::Access::View(e);  // writable, converted
  CHECK(c.kind == Model::kKind);
  CHECK(c.capacity == Model::capacity());
  CHECK(c.config == &ce.config());
  CHECK(c.rng == &ce.rng());
  CHECK(c.actions.pose == &ce.model().actions().pose(0));
  CHECK(c.actions.capacity == Model::capacity());
  CHECK(w.rng == c.rng);
  CHECK(w.actions.pose == c.actions.pose);
  CHECK(w.actions.clock == c.actions.clock);
  CHECK(w.has_pending == c.has_pending);
  CHECK(w.rejection == c.rejection);
  if constexpr (IsKnn<Model>::value) {
    CHECK(c.memory == &ce.model().entry(0));
    CHECK(*c.knn_count == ce.model().size());
    CHECK(w.knn_count == c.knn_count);
    CHECK(c.nearest == nullptr);
    CHECK(c.gng.weight == nullptr);
  } else {
    CHECK(*c.gng.count == ce.model().size());
    CHECK(*c.gng.num_inputs == ce.model().gng().num_inputs());
    CHECK(w.gng.weight == c.gng.weight);
    CHECK(c.memory == nullptr);
    CHECK(c.knn_count == nullptr);
  }
  std::memcpy(before, &e, sizeof e);
  std::size_t size = 0;
  REQUIRE(SaveModelImage(ce, buffer, sizeof buffer, &size) == Status::kOk);
  CHECK(std::memcmp(before, &e, sizeof e) == 0);
}

// The end a refused adoption showed (RefusedShown) is what the person saw, not what was learned:
// the image does not keep it, and after a load (a restart) the next step is the node's own.
TEST_CASE("model image: the refused end the robot last showed is not in the image, and a load clears it") {
  Engine<GngModel<4>> e;
  EngineConfig config = ImageConfig();
  config.learner = FewRewardsLearner();
  REQUIRE(e.Init(config, 5) == Status::kOk);
  for (int k = 0; k < 3; ++k) REQUIRE(e.Pretrain(Descriptor::Constant(0.2F * static_cast<float>(k))) == Status::kOk);
  static std::uint8_t clear[ModelImageCapacity<GngModel<4>>()];
  static std::uint8_t set[ModelImageCapacity<GngModel<4>>()];
  std::size_t clear_size = 0;
  std::size_t set_size = 0;
  REQUIRE(SaveModelImage(e, clear, sizeof clear, &clear_size) == Status::kOk);
  *image::Access::View(e).actions.shown = RefusedShown{Pose{3.0F, 4.0F, 0.0F}, 1, true};
  REQUIRE(e.model().actions().refused().set);
  REQUIRE(SaveModelImage(e, set, sizeof set, &set_size) == Status::kOk);
  CHECK(set_size == clear_size);
  CHECK(std::memcmp(clear, set, clear_size) == 0);
  REQUIRE(LoadModelImage(e, set, set_size) == Status::kOk);
  CHECK_FALSE(e.model().actions().refused().set);
}

TEST_CASE_TEMPLATE("model image: every flipped byte and every truncation is rejected, the engine untouched", Model,
                   GngModel<4>, KnnModel<4>, GngModel<100>, KnnModel<100>) {
  auto& f = GetFixture<Model>();
  const bool knn = IsKnn<Model>::value;
  const bool exhaustive = Model::capacity() == 4;
  PrepareTrained(f, knn);
  // The target engine: trained differently, with a pending decision.
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  Train(f.b, 6, 40, 10);
  Decision d;
  REQUIRE(f.b.DecideOn(Descriptor::Constant(0.4F), &d) == Status::kOk);
  f.Snapshot();

  int accepted = 0;
  int changed = 0;
  int tried = 0;
  const std::uint8_t masks[] = {0x01, 0x80, 0xFF};
  for (std::size_t at = 0; at < f.size; ++at) {
    if (!exhaustive && at >= kRngAt && at % 53 != 0 && at + 8 < f.size) continue;
    for (std::uint8_t mask : masks) {
      std::memcpy(f.work, f.image, f.size);
      f.work[at] ^= mask;
      ++tried;
      accepted += LoadModelImage(f.b, f.work, f.size) == Status::kOk ? 1 : 0;
      changed += f.Unchanged() ? 0 : 1;
    }
  }
  for (std::size_t n = 0; n < f.size; ++n) {
    if (!exhaustive && n >= kRngAt && n % 61 != 0 && n + 8 < f.size) continue;
    ++tried;
    accepted += LoadModelImage(f.b, f.image, n) == Status::kOk ? 1 : 0;
    changed += f.Unchanged() ? 0 : 1;
  }
  // One byte too many is refused too.
  std::memcpy(f.work, f.image, f.size);
  f.work[f.size] = 0;
  CHECK(LoadModelImage(f.b, f.work, f.size + 1) == Status::kCorruptImage);
  CHECK(tried > 300);
  CHECK(accepted == 0);
  CHECK(changed == 0);
  CHECK(f.b.has_pending());
  // The image itself still loads.
  CHECK(LoadModelImage(f.b, f.image, f.size) == Status::kOk);
}

TEST_CASE("model image: header errors name their check") {
  auto& f = GetFixture<GngModel<4>>();
  PrepareTrained(f, false);
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  f.Snapshot();
  CHECK(LoadModelImage(f.b, nullptr, 0) == Status::kTruncatedImage);
  CHECK(LoadModelImage(f.b, f.image, 3) == Status::kTruncatedImage);
  CHECK(LoadModelImage(f.b, f.image, 19) == Status::kTruncatedImage);
  CHECK(LoadModelImage(f.b, f.image, f.size - 1) == Status::kTruncatedImage);
  std::memcpy(f.work, f.image, f.size);
  f.work[0] = 'X';
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kBadMagic);
  std::memcpy(f.work, f.image, f.size);
  f.work[4] = 8;  // a version after this one
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kBadVersion);
  f.work[4] = 0;
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kBadVersion);
  std::memcpy(f.work, f.image, f.size);
  f.work[300] ^= 0x10;
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kBadChecksum);
  std::memcpy(f.work, f.image, f.size);
  f.work[6] = 2;  // says kNN
  FixCrc(f.work, f.size);
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kWrongModelKind);
  f.work[6] = 7;
  FixCrc(f.work, f.size);
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kCorruptImage);
  std::memcpy(f.work, f.image, f.size);
  f.work[8] = 5;
  FixCrc(f.work, f.size);
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kCapacityMismatch);
  CHECK(f.Unchanged());

  // Another model kind or capacity behind the engine.
  static Engine<KnnModel<4>> knn;
  REQUIRE(knn.Init(ImageConfig(), 1) == Status::kOk);
  CHECK(LoadModelImage(knn, f.image, f.size) == Status::kWrongModelKind);
  static Engine<GngModel<100>> big;
  REQUIRE(big.Init(ImageConfig(), 1) == Status::kOk);
  CHECK(LoadModelImage(big, f.image, f.size) == Status::kCapacityMismatch);
}

TEST_CASE("model image: a config mismatch is refused, a too small buffer fails cleanly") {
  auto& f = GetFixture<GngModel<4>>();
  PrepareTrained(f, false);
  EngineConfig other = ImageConfig();
  other.gng.eps_b = 0.051F;
  REQUIRE(f.b.Init(other, 3) == Status::kOk);
  f.Snapshot();
  CHECK(LoadModelImage(f.b, f.image, f.size) == Status::kConfigMismatch);
  other = ImageConfig();
  other.descriptor.ranges.coord_max[0] = 1.5F;  // the scaling ranges are part of the config
  REQUIRE(f.b.Init(other, 3) == Status::kOk);
  f.Snapshot();
  CHECK(LoadModelImage(f.b, f.image, f.size) == Status::kConfigMismatch);
  CHECK(f.Unchanged());

  std::memset(f.work, 0xA5, sizeof f.work);
  std::size_t size = 12345;
  CHECK(SaveModelImage(f.a, f.work, f.size - 1, &size) == Status::kBufferTooSmall);
  CHECK(SaveModelImage(f.a, nullptr, 0, &size) == Status::kBufferTooSmall);
  CHECK(size == 12345);
  int touched = 0;
  for (std::uint8_t byte : f.work) touched += byte == 0xA5 ? 0 : 1;
  CHECK(touched == 0);
  CHECK(SaveModelImage(f.a, f.work, f.size, &size) == Status::kOk);
  CHECK(size == f.size);
}

TEST_CASE("model image: hand-made images with a valid CRC and bad content are refused by name") {
  auto& f = GetFixture<GngModel<100>>();
  PrepareTrained(f, false);
  const std::size_t n = f.size;
  REQUIRE(f.a.model().size() >= 3);
  REQUIRE(f.a.model().size() < 100);
  std::size_t alive = 100;
  std::size_t dead = 100;
  for (std::size_t i = 0; i < 100; ++i) {
    if (f.a.model().alive(i) && alive == 100) alive = i;
    if (!f.a.model().alive(i) && dead == 100) dead = i;
  }
  REQUIRE(alive < 100);
  REQUIRE(dead < 100);
  std::size_t other = alive + 1;
  while (!f.a.model().alive(other)) ++other;
  const std::size_t edge = AgesAt<100>() + gng::EdgeIndex(alive, other);
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  f.Snapshot();
  auto load_patched = [&](auto patch) {
    std::memcpy(f.work, f.image, n);
    patch(f.work);
    FixCrc(f.work, n);
    return LoadModelImage(f.b, f.work, n);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 2 + 4 * 7, nan); }) == Status::kImageNonFinite);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(dead) + 2, inf); }) == Status::kImageNonFinite);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 82, -inf); }) == Status::kImageNonFinite);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 90, nan); }) == Status::kImageNonFinite);
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(alive) + 1] = 5; }) == Status::kImageBadReward);
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(dead) + 1] = 0xFE; }) == Status::kImageBadReward);
  CHECK(load_patched([&](std::uint8_t* w) { w[kModelAt + 4] = static_cast<std::uint8_t>(w[kModelAt + 4] + 1); }) ==
        Status::kImageBadCount);
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(dead)] = 1; }) == Status::kImageBadCount);  // alive, uncounted
  CHECK(load_patched([&](std::uint8_t* w) { w[edge] = 21; }) == Status::kImageBadEdge);  // > max_age 20
  CHECK(load_patched([&](std::uint8_t* w) { w[edge] = 0xFE; }) == Status::kImageBadEdge);
  CHECK(load_patched([&](std::uint8_t* w) { w[AgesAt<100>() + gng::EdgeIndex(alive, dead)] = 3; }) ==
        Status::kImageBadEdge);  // to a dead slot
  CHECK(load_patched([&](std::uint8_t* w) { w[edge] = 20; }) == Status::kOk);  // max_age itself is fine
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  f.Snapshot();
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(alive)] = 2; }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(dead) + 2 + 4, 0.25F); }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 2, 1e4F); }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 82, -1.0F); }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 94, 4.0F); }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { w[kRngAt + 8] = static_cast<std::uint8_t>(w[kRngAt + 8] & 0xFEU); }) ==
        Status::kCorruptImage);  // even PRNG increment
  // The step, search and stamp beside each pose.
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 98, nan); }) == Status::kImageNonFinite);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(alive) + 98, 0.0F); }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { PutF32(w + SlotAt(dead) + 98, 11.0F); }) == Status::kCorruptImage);
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(alive) + 102] = 0xFF; }) == Status::kOk);  // any search byte
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  f.Snapshot();
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(alive) + 106] = 0x40; }) == Status::kCorruptImage);  // stamp > clock
  // The region after the tried record: lo <= hi on each axis, no bound at -32768.
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(alive) + 109] = 0x00; w[SlotAt(alive) + 110] = 0x80; }) ==
        Status::kCorruptImage);  // x_lo = -32768
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(alive) + 113] = 0xFF; w[SlotAt(alive) + 114] = 0x7F;
                                            w[SlotAt(alive) + 115] = 0x00; w[SlotAt(alive) + 116] = 0x00; }) ==
        Status::kCorruptImage);  // y_lo = 32767 > y_hi = 0
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  f.Snapshot();
  CHECK(load_patched([&](std::uint8_t* w) { w[SlotAt(dead) + 109] = 0x00; w[SlotAt(dead) + 110] = 0x00; }) ==
        Status::kOk);  // x_lo = 0 <= x_hi: any box of the world
  REQUIRE(f.b.Init(ImageConfig(), 3) == Status::kOk);
  f.Snapshot();
  CHECK(load_patched([&](std::uint8_t* w) { w[16] ^= 1U; }) == Status::kConfigMismatch);  // hash
  CHECK(load_patched([&](std::uint8_t* w) { w[40] ^= 1U; }) == Status::kConfigMismatch);  // a range
  CHECK(f.Unchanged());

  // kNN: a count beyond the capacity, a bad reward, a NaN entry.
  auto& k = GetFixture<KnnModel<4>>();
  PrepareTrained(k, true);
  REQUIRE(k.b.Init(ImageConfig(), 3) == Status::kOk);
  k.Snapshot();
  auto knn_patched = [&](auto patch) {
    std::memcpy(k.work, k.image, k.size);
    patch(k.work);
    FixCrc(k.work, k.size);
    return LoadModelImage(k.b, k.work, k.size);
  };
  CHECK(knn_patched([&](std::uint8_t* w) { w[kModelAt] = 5; }) == Status::kImageBadCount);
  CHECK(knn_patched([&](std::uint8_t* w) { w[kModelAt] = 3; }) == Status::kCorruptImage);  // size disagrees
  CHECK(knn_patched([&](std::uint8_t* w) { w[KnnEntryAt(2)] = 9; }) == Status::kImageBadReward);
  CHECK(knn_patched([&](std::uint8_t* w) { PutF32(w + KnnEntryAt(1) + 1, nan); }) == Status::kImageNonFinite);
  CHECK(knn_patched([&](std::uint8_t* w) { PutF32(w + KnnEntryAt(3) + 81, inf); }) == Status::kImageNonFinite);
  CHECK(knn_patched([&](std::uint8_t* w) { PutF32(w + KnnEntryAt(0) + 1, -2000.0F); }) == Status::kCorruptImage);
  CHECK(knn_patched([&](std::uint8_t* w) { PutF32(w + KnnEntryAt(2) + 93, -0.5F); }) == Status::kCorruptImage);
  CHECK(k.Unchanged());
}

// The learner options beyond the paper, as the few-rewards preset sets them, with the whole
// component as the cluster (the spread option the preset does not use).
EngineConfig FewRewardsImageConfig() {
  EngineConfig c = ImageConfig();
  c.learner = FewRewardsLearner();
  // spread kTaught (the preset's): the image keeps which taught actions each node tried
  c.learner.init_heading = InitHeading::kRandom;  // as ImageConfig: fresh nodes draw from the PRNG
  return c;
}

TEST_CASE("model image: the rule, the few-reward options and the walk state round-trip") {
  auto& f = GetFixture<GngModel<100>>();
  REQUIRE(f.a.Init(FewRewardsImageConfig(), 11) == Status::kOk);
  Train(f.a, 5, 300, 200);
  {  // then the teacher moves one gesture's goal: its taught nodes miss and record what they tried
    Rng rng(5);
    Descriptor exemplars[3];
    for (auto& x : exemplars) x = test::UniformDescriptor(rng);
    for (int i = 0; i < 20; ++i) (void)test::TeachOnce(f.a, test::ClusteredDescriptor(rng, exemplars, 0), Goal{0.0F, -5.0F, 0.0F});
  }
  // The search state is not trivial: boxes cut (the preset's region search), stamps set, taught
  // actions tried.
  int searched = 0;
  int stamped = 0;
  int tried = 0;
  for (std::size_t i = 0; i < 100; ++i) {
    const Region& g = f.a.model().actions().region(i);
    searched += g.x_lo != kWholeWorld.x_lo || g.x_hi != kWholeWorld.x_hi || g.y_lo != kWholeWorld.y_lo ||
                        g.y_hi != kWholeWorld.y_hi
                    ? 1
                    : 0;
    stamped += f.a.model().actions().stamp(i) != 0U ? 1 : 0;
    tried += f.a.model().actions().tried(i) != 0U ? 1 : 0;
  }
  CHECK(searched > 0);
  CHECK(stamped > 0);
  CHECK(tried > 0);
  CHECK(f.a.model().actions().clock() > 0U);
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(f.image, f.size, &read) == Status::kOk);
  CHECK(ConfigHash(read) == ConfigHash(FewRewardsImageConfig()));
  CHECK(read.learner.rule == UpdateRule::kMonotone);
  CHECK(read.learner.world_half_extent == kTurtlesimHalfExtent);
  // The paper's engine refuses it; the same options load it and continue identically.
  REQUIRE(f.b.Init(ImageConfig(), 2) == Status::kOk);
  CHECK(LoadModelImage(f.b, f.image, f.size) == Status::kConfigMismatch);
  REQUIRE(f.b.Init(FewRewardsImageConfig(), 2) == Status::kOk);
  REQUIRE(LoadModelImage(f.b, f.image, f.size) == Status::kOk);
  CHECK(f.b.model().actions().clock() == f.a.model().actions().clock());
  std::size_t size2 = 0;
  REQUIRE(SaveModelImage(f.b, f.again, sizeof f.again, &size2) == Status::kOk);
  CHECK(std::memcmp(f.image, f.again, f.size) == 0);
  CHECK(DivergentSteps(f.a, f.b, 78, 150) == 0);
}

// The config and samples the version 1 fixture (data/model_image_v1.h) was written with.
EngineConfig V1Config() {
  EngineConfig c = test::UnitEngineConfig();
  c.gng.lambda = 10;
  c.gng.max_age = 20;
  c.gng.removal = IsolatedRemoval::kAll;  // the default when the fixtures were written
  return c;
}
Descriptor V1Sample(Rng& data, int g) {
  Descriptor d;
  for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = 0.2F * static_cast<float>(g) + 0.1F * data.Uniform01();
  return d;
}

// The fixtures' writing program took 12 more decisions after the save, on the samples that
// follow its 300 pretraining and 60 taught ones, each rewarded by the goal teacher: how many
// of the loaded engine's differ (x, y, theta, node bit for bit).
int DecisionsDifferingFromFixture(Engine<GngModel<8>>& e, const float (*want)[4]) {
  Rng data(7, 3);
  for (int i = 0; i < 300 + 60; ++i) (void)V1Sample(data, i < 300 ? i % 3 : (i - 300) % 3);
  int differ = 0;
  for (int i = 0; i < 12; ++i) {
    const int g = i % 3;
    Decision d;
    REQUIRE(e.DecideOn(V1Sample(data, g), &d) == Status::kOk);
    const float* w = want[i];
    differ += (d.action.x == w[0] && d.action.y == w[1] && d.action.theta == w[2] && static_cast<float>(d.node) == w[3]) ? 0 : 1;
    REQUIRE(e.Reward(GoalReward(d, kTableIGoals[g], e.config().learner.step_len)) == Status::kOk);
  }
  return differ;
}

TEST_CASE("model image: a version 1 image (before the learner options) loads as the paper's rule") {
  static Engine<GngModel<8>> e;
  const std::size_t n = sizeof test::kModelImageV1;
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(test::kModelImageV1, n, &read) == Status::kOk);
  CHECK(read.learner.rule == UpdateRule::kPaper);
  CHECK(read.learner.spread == Spread::kNone);
  CHECK(read.learner.step_growth == 1.0F);
  CHECK(read.learner.world_half_extent == 0.0F);
  CHECK(ConfigHash(read) == ConfigHash(V1Config()));
  // A monotone engine is not the one it was learned with.
  EngineConfig monotone = V1Config();
  monotone.learner.rule = UpdateRule::kMonotone;
  REQUIRE(e.Init(monotone, 1) == Status::kOk);
  CHECK(LoadModelImage(e, test::kModelImageV1, n) == Status::kConfigMismatch);
  // Every byte still matters.
  static std::uint8_t work[sizeof test::kModelImageV1];
  std::memcpy(work, test::kModelImageV1, n);
  work[n / 2] ^= 0x10U;
  CHECK(LoadModelImage(e, work, n) == Status::kBadChecksum);

  REQUIRE(e.Init(V1Config(), 1) == Status::kOk);
  REQUIRE(LoadModelImage(e, test::kModelImageV1, n) == Status::kOk);
  CHECK(DecisionsDifferingFromFixture(e, test::kExpectedAfterV1) == 0);
  // Saved again, it is a current (version 6) image of the same model.
  static std::uint8_t again[ModelImageCapacity<GngModel<8>>()];
  std::size_t size = 0;
  REQUIRE(SaveModelImage(e, again, sizeof again, &size) == Status::kOk);
  CHECK(again[4] == 6);
  CHECK(size == image::GngImageBytes(8));
}

TEST_CASE("engine: the rejection threshold is finite and in range, or nothing changes") {
  static Engine<GngModel<4>> e;
  REQUIRE(e.Init(ImageConfig(), 1) == Status::kOk);
  CHECK_FALSE(e.has_rejection_threshold());
  CHECK(e.SetRejectionThreshold(std::numeric_limits<float>::quiet_NaN()) == Status::kNonFiniteInput);
  CHECK(e.SetRejectionThreshold(std::numeric_limits<float>::infinity()) == Status::kNonFiniteInput);
  CHECK(e.SetRejectionThreshold(-0.1F) == Status::kInputOutOfRange);
  CHECK(e.SetRejectionThreshold(2e15F) == Status::kInputOutOfRange);
  CHECK_FALSE(e.has_rejection_threshold());
  REQUIRE(e.SetRejectionThreshold(0.0F) == Status::kOk);  // everything off a node is unknown
  CHECK(e.has_rejection_threshold());
  REQUIRE(e.SetRejectionThreshold(0.3F) == Status::kOk);
  CHECK(e.SetRejectionThreshold(-1.0F) == Status::kInputOutOfRange);
  CHECK(e.rejection_threshold() == 0.3F);
  e.ClearRejectionThreshold();
  CHECK_FALSE(e.has_rejection_threshold());
  REQUIRE(e.SetRejectionThreshold(0.3F) == Status::kOk);
  REQUIRE(e.Init(ImageConfig(), 1) == Status::kOk);  // a new model has none
  CHECK_FALSE(e.has_rejection_threshold());
}

TEST_CASE_TEMPLATE("model image: the rejection threshold round-trips, and a corrupt one is refused with the engine untouched",
                   Model, GngModel<4>, KnnModel<4>) {
  auto& f = GetFixture<Model>();
  PrepareTrained(f, IsKnn<Model>::value);
  const std::size_t at = RejectionAt(f.size);
  // No threshold: flag 0 and zero bits; it loads as none, over an engine that had one.
  f.a.ClearRejectionThreshold();
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
  const std::uint8_t none[] = {0, 0, 0, 0, 0};
  CHECK(std::memcmp(f.image + at, none, sizeof none) == 0);
  REQUIRE(f.b.Init(ImageConfig(), 5) == Status::kOk);
  REQUIRE(f.b.SetRejectionThreshold(0.7F) == Status::kOk);
  REQUIRE(LoadModelImage(f.b, f.image, f.size) == Status::kOk);
  CHECK_FALSE(f.b.has_rejection_threshold());
  // A threshold, bit for bit.
  const float threshold = 0x1.3c8f5cp-2F;
  REQUIRE(f.a.SetRejectionThreshold(threshold) == Status::kOk);
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
  REQUIRE(LoadModelImage(f.b, f.image, f.size) == Status::kOk);
  REQUIRE(f.b.has_rejection_threshold());
  CHECK(f.b.rejection_threshold() == threshold);
  std::size_t size2 = 0;
  REQUIRE(SaveModelImage(f.b, f.again, sizeof f.again, &size2) == Status::kOk);
  CHECK(std::memcmp(f.image, f.again, f.size) == 0);

  // Corrupt sections with a valid CRC: refused by name, the engine byte for byte as it was.
  REQUIRE(f.b.SetRejectionThreshold(0.7F) == Status::kOk);
  f.Snapshot();
  struct Case {
    std::uint8_t flag;
    float threshold;
    Status want;
  };
  const Case cases[] = {
      {1, std::numeric_limits<float>::quiet_NaN(), Status::kImageNonFinite},
      {1, std::numeric_limits<float>::infinity(), Status::kImageNonFinite},
      {1, -0.5F, Status::kCorruptImage},
      {1, -std::numeric_limits<float>::denorm_min(), Status::kCorruptImage},
      {1, 2e15F, Status::kCorruptImage},
      {2, 0.5F, Status::kCorruptImage},        // a flag that is neither
      {0, 0.5F, Status::kCorruptImage},        // a threshold without the flag
      {0, -0.0F, Status::kCorruptImage},       // none is all bits 0
  };
  int wrong = 0;
  for (const Case& c : cases) {
    std::memcpy(f.work, f.image, f.size);
    f.work[at] = c.flag;
    PutF32(f.work + at + 1, c.threshold);
    FixCrc(f.work, f.size);
    wrong += LoadModelImage(f.b, f.work, f.size) == c.want ? 0 : 1;
    wrong += f.Unchanged() ? 0 : 1;
  }
  CHECK(wrong == 0);
  CHECK(f.b.rejection_threshold() == 0.7F);
}

// The config the version 2 fixture (data/model_image_v2.h) was written with: V1Config() and
// options of version 2 (alternating search, adaptive steps, turtlesim's world).
EngineConfig V2Config() {
  EngineConfig c = V1Config();
  c.learner.search = HeadingSearch::kAlternate;
  c.learner.step_growth = 1.5F;
  c.learner.step_shrink = 0.5F;
  c.learner.step_min = 0.02F;
  c.learner.step_max = 1.0F;
  c.learner.world_half_extent = kTurtlesimHalfExtent;
  return c;
}

// An old fixture's header and config: its version byte, and the config read back hashes as the
// one it was written with.
EngineConfig ReadOldConfig(const std::uint8_t* image, std::size_t n, std::uint8_t version, const EngineConfig& written) {
  CHECK(image[4] == version);
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(image, n, &read) == Status::kOk);
  CHECK(ConfigHash(read) == ConfigHash(written));
  return read;
}

TEST_CASE("model image: a version 2 image (before the rejection section) loads with rejection off") {
  static Engine<GngModel<8>> e;
  const std::size_t n = sizeof test::kModelImageV2;
  const EngineConfig read = ReadOldConfig(test::kModelImageV2, n, 2, V2Config());
  REQUIRE(e.Init(V2Config(), 1) == Status::kOk);
  REQUIRE(e.SetRejectionThreshold(0.4F) == Status::kOk);
  static std::uint8_t work[sizeof test::kModelImageV2];
  std::memcpy(work, test::kModelImageV2, n);
  work[n - 9] ^= 0x01U;  // an edge age: every byte still matters
  CHECK(LoadModelImage(e, work, n) == Status::kBadChecksum);
  CHECK(e.rejection_threshold() == 0.4F);
  // Version 2 described in the sensor frame: a body-frame engine is not the one it was learned with.
  EngineConfig body = V2Config();
  body.descriptor.frame = DescriptorFrame::kBody;
  static Engine<GngModel<8>> other;
  REQUIRE(other.Init(body, 1) == Status::kOk);
  CHECK(LoadModelImage(other, test::kModelImageV2, n) == Status::kConfigMismatch);
  CHECK(read.descriptor.frame == DescriptorFrame::kSensor);
  REQUIRE(LoadModelImage(e, test::kModelImageV2, n) == Status::kOk);
  CHECK_FALSE(e.has_rejection_threshold());  // saved without one: nothing is rejected
  CHECK(DecisionsDifferingFromFixture(e, test::kExpectedAfterV2) == 0);
  // Saved again, it is a version 6 image: the version 2 config, a sensor frame byte, the
  // default medium rule byte, region settings and the paper's descriptor with its scaling, the same PRNG and model, and an empty
  // rejection section.
  static std::uint8_t again[ModelImageCapacity<GngModel<8>>()];
  std::size_t size = 0;
  REQUIRE(LoadModelImage(e, test::kModelImageV2, n) == Status::kOk);
  REQUIRE(SaveModelImage(e, again, sizeof again, &size) == Status::kOk);
  // Version 3 adds a frame byte, two tried bytes per slot (nothing tried) and the section,
  // version 4 the medium rule byte, version 5 the region settings (8 bytes) and a region per
  // slot (the whole world: nothing searched), version 6 the descriptor kind and its scaling (161).
  constexpr std::size_t kSlots = 8;
  constexpr std::size_t kOldSlot = kSlotBytes - 10;
  CHECK(size == n + 10 + 10 * kSlots + 5 + 161);
  CHECK(again[4] == 6);
  CHECK(std::memcmp(again + 20, test::kModelImageV2 + 20, 107) == 0);
  CHECK(again[127] == 0);  // DescriptorFrame::kSensor
  CHECK(again[128] == 0);  // MediumRule::kLinkedMean
  CHECK(std::memcmp(again + kRngAt, test::kModelImageV2 + 127, 16 + 10) == 0);  // PRNG, counts, clock
  for (std::size_t i = 0; i < kSlots; ++i) {
    const std::uint8_t* now = again + kRngAt + 26 + i * kSlotBytes;
    CHECK(std::memcmp(now, test::kModelImageV2 + 127 + 26 + i * kOldSlot, kOldSlot) == 0);
    CHECK(now[kOldSlot] == 0);
    CHECK(now[kOldSlot + 1] == 0);
    CHECK(std::memcmp(now + kOldSlot + 2, kWholeWorldBytes, 8) == 0);
  }
  const std::size_t edges_old = 127 + 26 + kSlots * kOldSlot;
  const std::size_t edges_now = kRngAt + 26 + kSlots * kSlotBytes;
  CHECK(std::memcmp(again + edges_now, test::kModelImageV2 + edges_old, n - 4 - edges_old) == 0);
  const std::uint8_t none[] = {0, 0, 0, 0, 0};
  CHECK(std::memcmp(again + size - 4 - sizeof none, none, sizeof none) == 0);
}

// A config byte of the current layout (at `at`, written as `value` for `changed`): it is read
// back, an engine without the change refuses the image, and the byte set to `bad` with a
// matching hash and CRC is a config no engine has. The engine stays untouched throughout.
void CheckConfigByte(const EngineConfig& changed, std::size_t at, std::uint8_t value, std::uint8_t bad) {
  auto& f = GetFixture<GngModel<4>>();
  REQUIRE(f.a.Init(changed, 11) == Status::kOk);
  Train(f.a, 5, 100, 20);
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
  CHECK(f.image[at] == value);
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(f.image, f.size, &read) == Status::kOk);
  CHECK(ConfigHash(read) == ConfigHash(changed));
  REQUIRE(f.b.Init(ImageConfig(), 2) == Status::kOk);  // without the change: another engine
  f.Snapshot();
  CHECK(LoadModelImage(f.b, f.image, f.size) == Status::kConfigMismatch);
  CHECK(f.Unchanged());
  std::memcpy(f.work, f.image, f.size);
  f.work[at] = bad;
  const std::uint32_t hash = Crc32(f.work + 20, kRngAt - 20);
  for (int k = 0; k < 4; ++k) f.work[16 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(hash >> (8 * k));
  FixCrc(f.work, f.size);
  CHECK(ReadModelImageConfig(f.work, f.size, &read) == Status::kCorruptImage);
  REQUIRE(f.b.Init(changed, 2) == Status::kOk);
  f.Snapshot();
  CHECK(LoadModelImage(f.b, f.work, f.size) == Status::kConfigMismatch);
  CHECK(f.Unchanged());
  REQUIRE(LoadModelImage(f.b, f.image, f.size) == Status::kOk);
}

TEST_CASE("model image: the descriptor frame is in the config, and a frame byte out of range is refused") {
  EngineConfig body = ImageConfig();
  body.descriptor.frame = DescriptorFrame::kBody;
  CheckConfigByte(body, 127, 1, 2);
}

// A version 6 image against the PRNG-and-model part of a version 3 or 4 image (old, old_n
// bytes from its PRNG to its end): the same bytes, except that every GNG<8> slot carries the
// whole world as its region (8 more bytes at its end).
void CheckSameModelAsVersion4(const std::uint8_t* now, std::size_t size, const std::uint8_t* old, std::size_t old_n) {
  constexpr std::size_t kSlots = 8;
  constexpr std::size_t kOldSlot = kSlotBytes - 8;
  CHECK(std::memcmp(now + kRngAt, old, 16 + 10) == 0);  // PRNG, inputs, count, clock
  for (std::size_t i = 0; i < kSlots; ++i) {
    const std::uint8_t* slot = now + kRngAt + 26 + i * kSlotBytes;
    CHECK(std::memcmp(slot, old + 26 + i * kOldSlot, kOldSlot) == 0);
    CHECK(std::memcmp(slot + kOldSlot, kWholeWorldBytes, 8) == 0);
  }
  const std::size_t rest_old = 26 + kSlots * kOldSlot;  // edges and the rejection section
  CHECK(std::memcmp(now + kRngAt + 26 + kSlots * kSlotBytes, old + rest_old, old_n - rest_old - 4) == 0);
  CHECK(size - 4 - (kRngAt + 26 + kSlots * kSlotBytes) == old_n - rest_old - 4);
}

// A version 3 or 4 fixture (n bytes, written with `config`, whose config is `old_config`
// bytes): every byte still matters, it loads with its threshold and repeats the writing
// program's next decisions, and saved again it is a version 6 image of `grown` more bytes,
// the old config first and the model with the whole world as every region. Returns the saved
// image (a static buffer) for the version's own checks.
const std::uint8_t* CheckOldFixture(Engine<GngModel<8>>& e, const std::uint8_t* image, std::size_t n,
                                    const EngineConfig& config, std::size_t old_config,
                                    const float (*expected)[4], std::size_t grown) {
  static std::uint8_t work[ModelImageCapacity<GngModel<8>>()];
  static std::uint8_t again[ModelImageCapacity<GngModel<8>>()];
  REQUIRE(n <= sizeof work);
  std::memcpy(work, image, n);
  work[n / 2] ^= 0x10U;
  REQUIRE(e.Init(config, 1) == Status::kOk);
  CHECK(LoadModelImage(e, work, n) == Status::kBadChecksum);
  REQUIRE(LoadModelImage(e, image, n) == Status::kOk);
  CHECK(e.rejection_threshold() == 0.7F);
  CHECK(DecisionsDifferingFromFixture(e, expected) == 0);
  REQUIRE(LoadModelImage(e, image, n) == Status::kOk);
  std::size_t size = 0;
  REQUIRE(SaveModelImage(e, again, sizeof again, &size) == Status::kOk);
  CHECK(size == n + grown);
  CHECK(again[4] == 6);
  CHECK(std::memcmp(again + 20, image + 20, old_config) == 0);
  CheckSameModelAsVersion4(again, size, image + 20 + old_config, n - 20 - old_config);
  return again;
}

// The config the version 3 fixture (data/model_image_v3.h) was written with: V2Config() and
// options of version 3 (spread of what was taught, the monotone rule, the body frame).
EngineConfig V3Config() {
  EngineConfig c = V2Config();
  c.learner.rule = UpdateRule::kMonotone;
  c.learner.spread = Spread::kTaught;
  c.descriptor.frame = DescriptorFrame::kBody;
  return c;
}

TEST_CASE("model image: a version 3 image (before the medium rules) loads with the default medium rule") {
  static Engine<GngModel<8>> e;
  const std::size_t n = sizeof test::kModelImageV3;
  const EngineConfig read = ReadOldConfig(test::kModelImageV3, n, 3, V3Config());
  CHECK(read.learner.medium == MediumRule::kLinkedMean);
  // Another medium rule is not the engine it was learned with.
  EngineConfig edge = V3Config();
  edge.learner.medium = MediumRule::kEdgeMean;
  REQUIRE(e.Init(edge, 1) == Status::kOk);
  CHECK(LoadModelImage(e, test::kModelImageV3, n) == Status::kConfigMismatch);
  // Saved again: the version 3 config, the medium byte and the region settings (1 + 8), a
  // region per slot (8 x 8).
  const std::uint8_t* again = CheckOldFixture(e, test::kModelImageV3, n, V3Config(), 108, test::kExpectedAfterV3, 1 + 8 + 8 * 8 + 161);
  CHECK(again[128] == 0);  // MediumRule::kLinkedMean
}

// The config the version 4 fixture (data/model_image_v4.h) was written with: V3Config() and
// the option of version 4 (the edge-mean medium rule).
EngineConfig V4Config() {
  EngineConfig c = V3Config();
  c.learner.medium = MediumRule::kEdgeMean;
  return c;
}

TEST_CASE("model image: a version 4 image (before the region search) loads with the whole world as every region") {
  static Engine<GngModel<8>> e;
  const std::size_t n = sizeof test::kModelImageV4;
  const EngineConfig read = ReadOldConfig(test::kModelImageV4, n, 4, V4Config());
  CHECK(read.learner.region_settle == LearnerConfig{}.region_settle);
  CHECK(read.learner.region_widen == LearnerConfig{}.region_widen);
  // Region settings of their own without the region search mean nothing: no engine holds them.
  EngineConfig settled = V4Config();
  settled.learner.region_settle = 0.3F;
  CHECK(e.Init(settled, 1) == Status::kInvalidConfig);
  // Saved again: the version 4 config and the region settings (8), a region per slot (8 x 8).
  (void)CheckOldFixture(e, test::kModelImageV4, n, V4Config(), 109, test::kExpectedAfterV4, 8 + 8 * 8 + 161);
  REQUIRE(LoadModelImage(e, test::kModelImageV4, n) == Status::kOk);
  for (std::size_t i = 0; i < 8; ++i) {  // loaded: the whole world as every region
    CHECK(e.model().actions().region(i).x_lo == kWholeWorld.x_lo);
    CHECK(e.model().actions().region(i).y_hi == kWholeWorld.y_hi);
  }
}

TEST_CASE("model image: the medium rule is in the config, and a rule byte out of range is refused") {
  EngineConfig within = ImageConfig();
  within.learner.medium = MediumRule::kAllWithin;
  CheckConfigByte(within, 128, 2, 3);
  EngineConfig edge = ImageConfig();
  edge.learner.medium = MediumRule::kEdgeMean;
  CheckConfigByte(edge, 128, 1, 200);
}

}  // namespace
}  // namespace beckon

namespace beckon {
namespace {

#if BECKON_WITH_STATISTICS
TEST_CASE("model image: the descriptor kind and its feature scaling are in the config (version 6)") {
  EngineConfig stats = ImageConfig();
  stats.descriptor.kind = DescriptorKind::kStatistics;
  for (std::size_t k = 0; k < kDescriptorDim; ++k) {
    stats.descriptor.features.offset[k] = 0.25F * static_cast<float>(k);
    stats.descriptor.features.scale[k] = 1.0F + static_cast<float>(k);
  }
  CheckConfigByte(stats, 137, 1, 2);  // after version 5's 117 config bytes
  // The scaling follows the kind byte: offsets, then scales, little-endian floats.
  auto& f = GetFixture<GngModel<4>>();
  REQUIRE(f.a.Init(stats, 11) == Status::kOk);
  Train(f.a, 5, 100, 20);
  REQUIRE(SaveModelImage(f.a, f.image, sizeof f.image, &f.size) == Status::kOk);
  float scale19 = 0.0F;
  std::memcpy(&scale19, f.image + 138 + 4 * 20 + 4 * 19, 4);
  CHECK(scale19 == 20.0F);
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(f.image, f.size, &read) == Status::kOk);
  CHECK(read.descriptor.kind == DescriptorKind::kStatistics);
  CHECK(read.descriptor.features.offset[3] == 0.75F);
}

TEST_CASE("model image: an image older than version 6 describes with the paper's instants") {
  static Engine<GngModel<8>> e;
  EngineConfig config = V4Config();
  config.descriptor.kind = DescriptorKind::kStatistics;
  for (float& s : config.descriptor.features.scale) s = 1.0F;
  REQUIRE(e.Init(config, 1) == Status::kOk);
  CHECK(LoadModelImage(e, test::kModelImageV4, sizeof test::kModelImageV4) == Status::kConfigMismatch);
  EngineConfig read;
  REQUIRE(ReadModelImageConfig(test::kModelImageV4, sizeof test::kModelImageV4, &read) == Status::kOk);
  CHECK(read.descriptor.kind == DescriptorKind::kDynamicInstants);
  REQUIRE(e.Init(V4Config(), 1) == Status::kOk);
  CHECK(LoadModelImage(e, test::kModelImageV4, sizeof test::kModelImageV4) == Status::kOk);
}
#endif

}  // namespace
}  // namespace beckon
