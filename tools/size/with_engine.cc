// Size-check image: one production engine (GNG, 100 nodes, 150-frame window) in a static,
// driven through every public entry point its image uses with volatile input so that nothing
// can be optimised away. tools/size_report measures it against base.cc. Built per image
// (tools/size/CMakeLists.txt), each against a core library of its own features:
//   BECKON_SIZE_IMAGE_PAPER  the paper's learner, GNG and descriptor, and the goal teacher;
//   BECKON_SIZE_IMAGE_TEACH  teach's default learner (FewRewardsLearner), the statistics
//                            descriptor (PushBody) beside the paper's, the spotter (PushLive,
//                            rejection) and the goal teacher.
// With BECKON_SIZE_WITH_STORE=1 it also saves the model to the board's storage region and
// loads it back (model image + two-slot store).
//
// Each engine call sits in its own out-of-line extern "C" function beckon_entry_*: the
// stack report roots its call-graph walk there (worst case over the entries; the small
// wrapper frame is included).
#include <cstdint>

#include "beckon/engine.h"
#include "beckon/teacher.h"
#include "budgets.h"
#if BECKON_SIZE_IMAGE_TEACH
#include "beckon/spotter.h"
#endif
#if BECKON_SIZE_WITH_STORE
#include "beckon/model_store.h"
#endif

#if BECKON_SIZE_IMAGE_PAPER == BECKON_SIZE_IMAGE_TEACH
#error "define one of BECKON_SIZE_IMAGE_PAPER and BECKON_SIZE_IMAGE_TEACH"
#endif
#if BECKON_SIZE_IMAGE_PAPER
static_assert(beckon::kCompiledFeatures == 0U, "the paper image has no feature beyond the paper");
#define BECKON_SIZE_RAM_BUDGET BECKON_PAPER_RAM_BUDGET
#else
static_assert(beckon::kCompiledFeatures == (beckon::RequiredFeatures(beckon::FewRewardsLearner()) |
                                            beckon::Bit(beckon::Feature::kStatistics)),
              "the teach image has exactly teach's default learner and descriptor");
#define BECKON_SIZE_RAM_BUDGET BECKON_TEACH_RAM_BUDGET
#endif

namespace {

beckon::GngEngine engine;
beckon::Decision decision;
#if BECKON_SIZE_IMAGE_TEACH
beckon::Spotter spotter;  // the continuous mode: spotter + rejection (spotter.h)
beckon::Spot spot;
bool spot_due = false;
beckon::Vocabulary vocabulary;  // BECKON_MAX_GESTURES gestures: 8 unless the firmware sets it
#endif
#if BECKON_SIZE_WITH_STORE
beckon::ModelStore store;
std::uint8_t image[beckon::ModelImageCapacity<beckon::GngModel<beckon::kMaxNodes>>()];  // save / load scratch
#endif

// The optimiser must treat inputs as unknown and outputs as observed.
volatile float input[3] = {0.1F, 0.2F, 2.5F};
volatile std::uint32_t input_seed = 42U;
volatile int input_reward = 1;
volatile std::uint8_t input_gesture = 0U;
volatile std::uint32_t sink = 0U;

beckon::Vec3 VolatileFrame() {
  const float x = input[0];
  const float y = input[1];
  const float z = input[2];
  return beckon::Vec3(x, y, z);
}

beckon::Descriptor VolatileDescriptor() {
  beckon::Descriptor d;
  for (int k = 0; k < d.size(); ++k) d[k] = input[k % 3];
  return d;
}

}  // namespace

// The RAM budget at compile time (tools/size_report measures the linked image): a capacity
// (BECKON_MAX_NODES) or a member that outgrows it fails here, before any report runs. The
// paper image is known to be over its budget (tools/size/known_over_budget.txt: 100 nodes, the
// paper's actions, the window and the descriptor scratch take 18,554 B), so it is held to the
// size it has (the gate's 3 % over the engine's 18,864 B) until that line goes.
#if BECKON_SIZE_IMAGE_TEACH
static_assert(sizeof(beckon::GngEngine) + sizeof(beckon::Spotter) + sizeof(beckon::Vocabulary) <= BECKON_SIZE_RAM_BUDGET,
              "engine + spotter + vocabulary exceed the teach image's RAM budget (tools/size/budgets.h)");
#else
static_assert(sizeof(beckon::GngEngine) <= 18864U * 103U / 100U,
              "one GngEngine outgrew the paper image's known size (tools/size/known_over_budget.txt)");
#endif

extern "C" {

__attribute__((noinline)) int beckon_entry_init() {
  beckon::EngineConfig config;
  for (int a = 0; a < 3; ++a) {
    config.descriptor.ranges.coord_min[a] = input[0];
    config.descriptor.ranges.coord_max[a] = input[2];
  }
#if BECKON_SIZE_IMAGE_TEACH
  config.learner = beckon::FewRewardsLearner();
  config.descriptor.kind = beckon::DescriptorKind::kStatistics;
  for (std::size_t k = 0; k < beckon::kDescriptorDim; ++k) {
    config.descriptor.features.offset[k] = input[0];
    config.descriptor.features.scale[k] = input[2];
  }
#endif
  return static_cast<int>(engine.Init(config, input_seed));
}

__attribute__((noinline)) int beckon_entry_push_frame() { return static_cast<int>(engine.PushFrame(VolatileFrame())); }

#if BECKON_SIZE_IMAGE_TEACH
__attribute__((noinline)) int beckon_entry_push_body() {
  beckon::BodyFrame f;
  f.hand_left = VolatileFrame();
  f.hand_right = VolatileFrame() * 1.5F;
  f.shoulder_left = VolatileFrame() * 0.5F;
  f.shoulder_right = VolatileFrame() * 0.6F;
  f.shoulder_centre = VolatileFrame() * 0.55F;
  f.hip_centre = VolatileFrame() * 0.25F;
  return static_cast<int>(engine.PushBody(f));
}
#endif

__attribute__((noinline)) int beckon_entry_decide() { return static_cast<int>(engine.Decide(&decision)); }

__attribute__((noinline)) int beckon_entry_decide_on() {
  return static_cast<int>(engine.DecideOn(VolatileDescriptor(), &decision));
}

// The reward arrives as a number (a button, a serial byte): RewardFromInt is the firmware's path.
__attribute__((noinline)) int beckon_entry_reward() {
  beckon::Reward r = beckon::Reward::kUnset;
  const beckon::Status s = beckon::RewardFromInt(input_reward, &r);
  return static_cast<int>(beckon::Ok(s) ? engine.Reward(r) : s);
}

#if BECKON_SIZE_IMAGE_TEACH
// The teaching image's gestures are data (issue 26): a vocabulary of BECKON_MAX_GESTURES, the
// paper's three and one added at run time, saved and loaded with the model.
__attribute__((noinline)) int beckon_entry_vocabulary() {
  vocabulary = beckon::PaperVocabulary();
  const char key[2] = {static_cast<char>('a' + input_gesture % 26U), '\0'};
  return static_cast<int>(vocabulary.Add(key, key, beckon::Goal{input[0], input[1], input[2]}));
}

__attribute__((noinline)) int beckon_entry_teacher() {
  const auto g = static_cast<beckon::Gesture>(input_gesture % vocabulary.size());
  const beckon::Reward r = beckon::GoalReward(decision, vocabulary.GoalOf(g), engine.config().learner.step_len);
  return static_cast<int>(r);
}
#else
__attribute__((noinline)) int beckon_entry_teacher() {
  const auto g = static_cast<std::size_t>(input_gesture % beckon::kPaperGestures);
  const beckon::Reward r = beckon::GoalReward(decision, beckon::kTableIGoals[g], engine.config().learner.step_len);
  return static_cast<int>(r);
}
#endif

#if BECKON_SIZE_IMAGE_TEACH
__attribute__((noinline)) int beckon_entry_spotter_init() {
  beckon::SpotterConfig config;
#if BECKON_WITH_FOLLOW  // the person spotter, where it is compiled in (issue 22)
  if (input_gesture == 0U) config.mode = beckon::SpotMode::kFollow;
#endif
  return static_cast<int>(spotter.Init(config));
}

__attribute__((noinline)) int beckon_entry_push_live() {
  beckon::SpotterFrame f;
  f.hand = VolatileFrame();
  f.hip_centre = VolatileFrame() * 0.5F;
  f.shoulder_centre = VolatileFrame() * 0.75F;
#if BECKON_WITH_FOLLOW || BECKON_WITH_STATISTICS
  f.hand_right = f.hand;
  f.hand_left = VolatileFrame() * 0.9F;
  f.shoulder_left = VolatileFrame() * 0.7F;
  f.shoulder_right = VolatileFrame() * 0.8F;
#endif
  return static_cast<int>(beckon::PushLive(engine, spotter, f, &spot, &spot_due));
}

#if BECKON_WITH_STATISTICS
// The segment descriptor: the statistics of the last frames of a spot (Engine::DescribeLast).
__attribute__((noinline)) int beckon_entry_describe_segment() {
  beckon::Descriptor xi = beckon::Descriptor::Zero();
  return static_cast<int>(engine.DescribeLast(beckon::SpotFrames(spot), &xi)) + static_cast<int>(xi[0] > 0.0F);
}
#endif

__attribute__((noinline)) int beckon_entry_reject() {
  beckon::Descriptor xi;
  const beckon::Status s = engine.Describe(&xi);
  const float threshold = input[0];
  return static_cast<int>(s) + (beckon::IsUnknown(engine.model(), xi, threshold) ? 1 : 0);
}

__attribute__((noinline)) int beckon_entry_threshold() {
  const float a = input[0];
  const float b = input[1];
  const float c = input[2];
  float d_sq[4] = {a, b, c, a};
  float t = 0.0F;
  const beckon::Status s = beckon::RejectionThreshold(d_sq, 4, b, c, &t);
  sink = sink + static_cast<std::uint32_t>(t);
  return static_cast<int>(s);
}
#endif

__attribute__((noinline)) int beckon_entry_pretrain() {
  return static_cast<int>(engine.Pretrain(VolatileDescriptor()));
}

#if BECKON_SIZE_WITH_STORE
__attribute__((noinline)) int beckon_entry_save() {
  beckon::Status s = store.Init(beckon::port::DefaultStorage());
#if BECKON_SIZE_IMAGE_TEACH
  if (s == beckon::Status::kOk) s = store.SaveEngine(engine, vocabulary, image, sizeof image);
#else
  if (s == beckon::Status::kOk) s = store.SaveEngine(engine, image, sizeof image);
#endif
  return static_cast<int>(s);
}

#if BECKON_SIZE_IMAGE_TEACH
__attribute__((noinline)) int beckon_entry_load() {
  return static_cast<int>(store.LoadEngine(engine, &vocabulary, image, sizeof image));
}
#else
__attribute__((noinline)) int beckon_entry_load() { return static_cast<int>(store.LoadEngine(engine, image, sizeof image)); }
#endif
#endif

}  // extern "C"

int main() {
  std::uint32_t status = static_cast<std::uint32_t>(beckon_entry_init());
#if BECKON_SIZE_IMAGE_TEACH
  status |= static_cast<std::uint32_t>(beckon_entry_vocabulary());  // before the teacher: its goals
#endif
  for (std::size_t i = 0; i < beckon::kWindowFrames; ++i) {
    status |= static_cast<std::uint32_t>(beckon_entry_push_frame());
#if BECKON_SIZE_IMAGE_TEACH
    status |= static_cast<std::uint32_t>(beckon_entry_push_body());
#endif
  }
  status |= static_cast<std::uint32_t>(beckon_entry_pretrain());
#if BECKON_SIZE_IMAGE_TEACH
  status |= static_cast<std::uint32_t>(beckon_entry_spotter_init());
  status |= static_cast<std::uint32_t>(beckon_entry_push_live());
  status |= static_cast<std::uint32_t>(beckon_entry_reject());
#if BECKON_WITH_STATISTICS
  status |= static_cast<std::uint32_t>(beckon_entry_describe_segment());
#endif
  status |= static_cast<std::uint32_t>(beckon_entry_threshold());
#endif
  status |= static_cast<std::uint32_t>(beckon_entry_decide());
  input_reward = beckon_entry_teacher();
  status |= static_cast<std::uint32_t>(beckon_entry_reward());
  status |= static_cast<std::uint32_t>(beckon_entry_decide_on());
  status |= static_cast<std::uint32_t>(beckon_entry_reward());
#if BECKON_SIZE_WITH_STORE
  status |= static_cast<std::uint32_t>(beckon_entry_save());
  status |= static_cast<std::uint32_t>(beckon_entry_load());
#endif
  sink = status + decision.node + static_cast<std::uint32_t>(decision.action.x * 1000.0F);
  return static_cast<int>(status);
}
