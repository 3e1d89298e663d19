// The vocabulary (teacher.h) and its section of the model image (version 7): every refusal
// with its status and nothing changed, the paper's three as the default, round trips, older
// images as the paper's three, and a vocabulary beyond a build's capacity refused by name.
// Runs on the host and on the target: CHECK only, all state in statics, no heap.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "beckon/engine.h"
#include "beckon/math.h"
#include "beckon/model_image.h"
#include "beckon/teacher.h"
#include "test_support.h"

namespace beckon {
namespace vocabulary_test {

constexpr float kDeg = 0.017453292F;

// The seven MSRC-12 gestures of host/data/vocabularies/msrc12-seven.json.
template <std::size_t kCap>
Status AddSeven(BasicVocabulary<kCap>* v) {
  *v = BasicVocabulary<kCap>::Paper();
  BECKON_TRY(v->Add("lift_arms", "lift outstretched arms", Goal{-3.95F, 3.95F, 135.0F * kDeg}));
  BECKON_TRY(v->Add("wind_it_up", "wind it up", Goal{0.0F, 4.5F, 90.0F * kDeg}));
  BECKON_TRY(v->Add("throw", "throw", Goal{4.5F, 0.0F, 0.0F}));
  return v->Add("change_weapon", "change weapon", Goal{-4.5F, 0.0F, 3.14159265F});
}

template <std::size_t kCap>
bool SameBytes(const BasicVocabulary<kCap>& a, const BasicVocabulary<kCap>& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void Reseal(std::uint8_t* image, std::size_t size) {
  const std::uint32_t crc = Crc32(image, size - 4);
  for (int k = 0; k < 4; ++k) image[size - 4 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(crc >> (8 * k));
}

EngineConfig SmallConfig() {
  EngineConfig c = test::UnitEngineConfig();
  c.gng.lambda = 10;
  return c;
}

void Train(GngEngine& e) {
  Rng rng(5);
  Descriptor exemplars[3];
  for (auto& x : exemplars) x = test::UniformDescriptor(rng);
  for (int i = 0; i < 200; ++i) {
    const Status s = e.Pretrain(test::ClusteredDescriptor(rng, exemplars, static_cast<std::size_t>(i % 3)));
    CHECK((s == Status::kOk || s == Status::kCapacityExhausted));
  }
  for (int i = 0; i < 60; ++i) {
    const auto g = static_cast<std::size_t>(i % 3);
    (void)test::TeachOnce(e, test::ClusteredDescriptor(rng, exemplars, g), kTableIGoals[g]);
  }
}

struct Lab {
  GngEngine a;
  GngEngine b;
  std::uint8_t image[ModelImageCapacity<GngModel<kMaxNodes>>()];
  std::uint8_t again[ModelImageCapacity<GngModel<kMaxNodes>>()];
  std::uint8_t work[ModelImageCapacity<GngModel<kMaxNodes>>()];
  unsigned char snapshot[sizeof(GngEngine)];
  std::size_t size = 0;
  Vocabulary seven;
  Vocabulary got;
  Vocabulary before;
};

Lab& GetLab() {
  static Lab lab;
  return lab;
}

// A trained engine saved with the seven gestures into lab.image; lab.b a differently trained
// engine to load into, snapshotted.
Lab& Prepare() {
  Lab& lab = GetLab();
  REQUIRE(lab.a.Init(SmallConfig(), 11) == Status::kOk);
  Train(lab.a);
  REQUIRE(AddSeven(&lab.seven) == Status::kOk);
  REQUIRE(SaveModelImage(lab.a, lab.seven, lab.image, sizeof lab.image, &lab.size) == Status::kOk);
  REQUIRE(lab.b.Init(SmallConfig(), 3) == Status::kOk);
  std::memcpy(lab.snapshot, &lab.b, sizeof lab.b);
  return lab;
}

bool Unchanged(const Lab& lab) { return std::memcmp(lab.snapshot, &lab.b, sizeof lab.b) == 0; }

std::size_t GestureAt(std::size_t i) {
  return image::GngImageBytes(kMaxNodes) - image::kRejectionBytes - kModelImageCrcBytes + 1 + i * image::kGestureBytes;
}

TEST_CASE("vocabulary: the paper's three with Table I's goals are the default") {
  static const Vocabulary v = PaperVocabulary();
  REQUIRE(v.size() == kPaperGestures);
  CHECK(Vocabulary::capacity() == kMaxGestures);
  CHECK(kMaxGestures == 8);  // the capacity; a firmware may build with another
  for (std::size_t g = 0; g < kPaperGestures; ++g) {
    const auto gesture = static_cast<Gesture>(g);
    CHECK(std::strcmp(v.Key(gesture), GestureKey(gesture)) == 0);
    CHECK(std::strcmp(v.Title(gesture), GestureTitle(gesture)) == 0);
    CHECK(v.GoalOf(gesture).x == kTableIGoals[g].x);
    CHECK(v.GoalOf(gesture).y == kTableIGoals[g].y);
    CHECK(v.GoalOf(gesture).theta == kTableIGoals[g].theta);
  }
  CHECK(std::strcmp(v.Key(Gesture::kGoAway), "go_away") == 0);
  Gesture found = Gesture::kComeCloser;
  CHECK(v.Find("stop", &found));
  CHECK(found == Gesture::kStop);
  CHECK_FALSE(v.Find("sto", &found));
  CHECK_FALSE(v.Find("", &found));
}

TEST_CASE("vocabulary: every refusal has its status and changes nothing") {
  static BasicVocabulary<4> v;
  v = BasicVocabulary<4>::Paper();
  static BasicVocabulary<4> before;
  before = v;
  const Goal ok{1.0F, -2.0F, 0.5F};
  CHECK(v.Add("stop", "stop again", ok) == Status::kDuplicateGesture);
  CHECK(v.Add("", "nameless", ok) == Status::kBadGestureName);
  CHECK(v.Add("turn around", "turn around", ok) == Status::kBadGestureName);  // a key is one token
  CHECK(v.Add("turn_around", "", ok) == Status::kBadGestureName);
  CHECK(v.Add("a_key_of_twenty_four_chr", "too long", ok) == Status::kBadGestureName);  // 24 + NUL > 24 bytes
  CHECK(v.Add("tab", "a\ttab", ok) == Status::kBadGestureName);
  CHECK(v.Add(nullptr, "null", ok) == Status::kBadGestureName);
  CHECK(v.Add("far", "far away", Goal{5.6F, 0.0F, 0.0F}) == Status::kGoalOutsideWorld);  // beyond 5.5444
  CHECK(v.Add("far", "far away", Goal{0.0F, -5.6F, 0.0F}) == Status::kGoalOutsideWorld);
  CHECK(v.Add("spin", "spin", Goal{0.0F, 0.0F, 3.2F}) == Status::kGoalOutsideWorld);  // theta beyond pi
  CHECK(v.Add("nan", "nan", Goal{std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F}) == Status::kGoalOutsideWorld);
  CHECK(v.Add("small", "small world", ok, 0.5F) == Status::kGoalOutsideWorld);  // a world the caller names
  CHECK(SameBytes(v, before));
  CHECK(v.Add("a_key_of_twenty_three_c", "twenty-three bytes fit", ok) == Status::kOk);
  CHECK(v.size() == 4);
  before = v;
  CHECK(v.Add("fifth", "one too many", ok) == Status::kVocabularyFull);
  CHECK(SameBytes(v, before));
  CHECK(std::strcmp(StatusName(Status::kVocabularyFull), "vocabulary-full") == 0);
  CHECK(std::strcmp(StatusName(Status::kDuplicateGesture), "duplicate-gesture") == 0);
  CHECK(std::strcmp(StatusName(Status::kGoalOutsideWorld), "goal-outside-world") == 0);
  CHECK(std::strcmp(StatusName(Status::kBadGestureName), "bad-gesture-name") == 0);
  // The edge of the world is inside it.
  static BasicVocabulary<8> edge;
  edge = BasicVocabulary<8>::Paper();
  CHECK(edge.Add("wall", "at the wall", Goal{kTurtlesimHalfExtent, -kTurtlesimHalfExtent, -kPi}) == Status::kOk);
}

TEST_CASE("model image: the vocabulary round-trips bit-exact (version 7)") {
  Lab& lab = Prepare();
  CHECK(lab.size == image::GngImageBytes(kMaxNodes, 7));
  CHECK(lab.size == image::GngImageBytes(kMaxNodes) + 1 + 7 * image::kGestureBytes);
  CHECK(lab.image[4] == 7);
  CHECK(lab.image[GestureAt(0) - 1] == 7);  // the count
  CHECK(std::memcmp(lab.image + GestureAt(3), "lift_arms\0\0", 11) == 0);
  REQUIRE(LoadModelImage(lab.b, lab.image, lab.size, &lab.got) == Status::kOk);
  CHECK(lab.got.size() == 7);
  CHECK(lab.got.SameAs(lab.seven));
  CHECK(std::strcmp(lab.got.Title(static_cast<Gesture>(6)), "change weapon") == 0);
  CHECK(lab.got.GoalOf(static_cast<Gesture>(4)).y == 4.5F);
  std::size_t n = 0;
  REQUIRE(SaveModelImage(lab.b, lab.got, lab.again, sizeof lab.again, &n) == Status::kOk);
  CHECK(n == lab.size);
  CHECK(std::memcmp(lab.again, lab.image, n) == 0);
  // Without a vocabulary the same engine saves version 6, the model bytes unchanged.
  REQUIRE(SaveModelImage(lab.b, lab.again, sizeof lab.again, &n) == Status::kOk);
  CHECK(n == image::GngImageBytes(kMaxNodes));
  CHECK(lab.again[4] == 6);
  CHECK(std::memcmp(lab.again + 20, lab.image + 20, GestureAt(0) - 1 - 20) == 0);
  // The vocabulary is read without loading the model too.
  static Vocabulary read;
  REQUIRE(ReadModelImageVocabulary(lab.image, lab.size, &read) == Status::kOk);
  CHECK(read.SameAs(lab.seven));
  // A plain load checks the section and drops it.
  CHECK(LoadModelImage(lab.b, lab.image, lab.size) == Status::kOk);
}

TEST_CASE("model image: an image without a vocabulary (version 6) loads as the paper's three") {
  Lab& lab = Prepare();
  REQUIRE(SaveModelImage(lab.a, lab.image, sizeof lab.image, &lab.size) == Status::kOk);
  REQUIRE(lab.image[4] == 6);
  lab.got = lab.seven;  // replaced, not appended to
  REQUIRE(LoadModelImage(lab.b, lab.image, lab.size, &lab.got) == Status::kOk);
  CHECK(lab.got.SameAs(PaperVocabulary()));
  static Vocabulary read;
  read = lab.seven;
  REQUIRE(ReadModelImageVocabulary(lab.image, lab.size, &read) == Status::kOk);
  CHECK(read.SameAs(PaperVocabulary()));
}

TEST_CASE("model image: a vocabulary beyond the build's capacity is refused as vocabulary-full") {
  Lab& lab = Prepare();
  static BasicVocabulary<4> small;
  small = BasicVocabulary<4>::Paper();
  static BasicVocabulary<4> small_before;
  small_before = small;
  CHECK(LoadModelImage(lab.b, lab.image, lab.size, &small) == Status::kVocabularyFull);
  CHECK(Unchanged(lab));
  CHECK(SameBytes(small, small_before));
  CHECK(ReadModelImageVocabulary(lab.image, lab.size, &small) == Status::kVocabularyFull);
  static BasicVocabulary<7> exact;
  CHECK(LoadModelImage(lab.b, lab.image, lab.size, &exact) == Status::kOk);
  CHECK(exact.size() == 7);
}

TEST_CASE("model image: a corrupt vocabulary section is refused, the engine and vocabulary untouched") {
  Lab& lab = Prepare();
  lab.before = lab.seven;
  lab.got = lab.seven;
  auto refused = [&lab](std::size_t size) {
    const Status s = LoadModelImage(lab.b, lab.work, size, &lab.got);
    CHECK(Unchanged(lab));
    CHECK(SameBytes(lab.got, lab.before));
    return s;
  };
  // A duplicate key: gesture 4's key spelled as gesture 3's.
  std::memcpy(lab.work, lab.image, lab.size);
  std::memcpy(lab.work + GestureAt(4), lab.work + GestureAt(3), kGestureKeyBytes);
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  // An empty key, a key with a space, a key without its NUL, padding not NUL.
  std::memcpy(lab.work, lab.image, lab.size);
  lab.work[GestureAt(5)] = 0;
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  std::memcpy(lab.work, lab.image, lab.size);
  lab.work[GestureAt(5) + 2] = ' ';
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  std::memcpy(lab.work, lab.image, lab.size);
  std::memset(lab.work + GestureAt(5), 'k', kGestureKeyBytes);
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  std::memcpy(lab.work, lab.image, lab.size);
  lab.work[GestureAt(5) + kGestureKeyBytes - 1] = 'x';  // after the NUL of "throw"
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  // A goal outside the world, and a NaN goal.
  const std::size_t goal_at = GestureAt(6) + kGestureKeyBytes + kGestureTitleBytes;
  std::memcpy(lab.work, lab.image, lab.size);
  const float far = 6.0F;
  std::uint32_t bits = 0;
  std::memcpy(&bits, &far, sizeof bits);
  for (int k = 0; k < 4; ++k) lab.work[goal_at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(bits >> (8 * k));
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  std::memcpy(lab.work, lab.image, lab.size);
  const std::uint8_t nan[4] = {0x00, 0x00, 0xC0, 0x7F};
  std::memcpy(lab.work + goal_at + 4, nan, 4);
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kImageNonFinite);
  // A count that disagrees with the size.
  std::memcpy(lab.work, lab.image, lab.size);
  lab.work[GestureAt(0) - 1] = 6;
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  // A version 6 header on a version 7 image: the section is trailing bytes then.
  std::memcpy(lab.work, lab.image, lab.size);
  lab.work[4] = 6;
  Reseal(lab.work, lab.size);
  CHECK(refused(lab.size) == Status::kCorruptImage);
  // Unsealed, the CRC refuses every flipped byte of the section.
  int accepted = 0;
  for (std::size_t at = GestureAt(0) - 1; at < GestureAt(7); ++at) {
    std::memcpy(lab.work, lab.image, lab.size);
    lab.work[at] ^= 0x01;
    accepted += LoadModelImage(lab.b, lab.work, lab.size, &lab.got) == Status::kOk ? 1 : 0;
  }
  CHECK(accepted == 0);
  CHECK(Unchanged(lab));
  CHECK(LoadModelImage(lab.b, lab.image, lab.size, &lab.got) == Status::kOk);
}

}  // namespace vocabulary_test
}  // namespace beckon
