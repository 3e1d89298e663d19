#pragma once
// The example firmware's learning loop, platform-neutral: the same source file is compiled
// into the firmware (port/mps2_an386/example) and into a host program (tests/trace), and the
// two must print identical traces for the same config (tests/trace compares them).
//
//   pretrain the GNG on the ideal dataset of the three takes (algorithm.md §1: +-5 % noisy copies of
//   each take's raw descriptor) -> per step: stream one take frame by frame into the engine's
//   window, Decide, goal teacher (GoalReward, Table I), Reward -> one text line per decision.
//
// It owns no engine: the caller passes one (firmware keeps it in a static). Text goes to a
// caller-supplied sink, one complete line per call; nothing here allocates or does I/O.

#include <cstddef>
#include <cstdint>

#include "beckon/engine.h"
#include "beckon/teacher.h"
#include "gesture_takes.h"
#include "text_line.h"

namespace beckon::example {

/// Receives each output line (including its '\n'); context is the caller's.
struct LineSink {
  void* context;
  void (*write)(void* context, const char* text, std::size_t length);
};

/// Writes the line to the sink.
inline void Emit(const LineSink& sink, TextLine& line) {
  std::size_t length = 0;
  const char* text = line.Finish(&length);
  sink.write(sink.context, text, length);
}

struct LoopConfig {
  std::uint64_t engine_seed;     ///< Engine::Init seed
  std::uint64_t stream_seed;     ///< the loop's own PRNG: pretraining noise, frame noise
  std::uint32_t pretrain_inputs;  ///< GNG pretraining inputs (algorithm.md §2: 50 epochs x 300 = 15000)
  std::uint32_t max_steps;       ///< decisions at most
  bool stop_when_learned;        ///< stop once each gesture earned reward 0, then verify
  float frame_noise_m;           ///< +- uniform noise added to every coordinate (0 = as recorded)
  bool print_steps;              ///< one line per decision (else only learned / summary lines)
  bool few_rewards = false;      ///< the few-rewards learner (FewRewardsLearner) instead of the paper's
};

/// The firmware demo: the takes as recorded, until all three gestures are learned.
inline constexpr LoopConfig kDemoConfig = {1U, 2U, 15000U, 3000U, true, 0.0F, true};

/// The host/target trace comparison: 10,000 decisions on noisy streams (+-5 mm per
/// coordinate, so descriptors, reference nodes and the GNG keep changing), never stopping.
inline constexpr LoopConfig kTraceConfig = {7U, 8U, 15000U, 10000U, false, 0.005F, true};
/// The same with the few-rewards learner (monotone rule, spread, adaptive steps, search, clamp).
inline constexpr LoopConfig kTraceFewRewardsConfig = {7U, 8U, 15000U, 10000U, false, 0.005F, true, true};

/// The goal teacher's done tolerance: the paper's step length, whatever the learner's steps.
inline constexpr float kGoalTolerance = 0.1F;

struct LoopResult {
  Status status = Status::kOk;  ///< first engine error (the loop stops there)
  std::uint32_t steps = 0;
  std::uint32_t learned_step[kPaperGestures] = {};  ///< first step with reward 0; 0 = never
  std::uint32_t rewards[3] = {};  ///< count of -1, 0, +1
  bool all_learned = false;
  bool verified = false;  ///< (stop_when_learned) one more round gave reward 0 for all three
  std::uint32_t digest = 0;  ///< FNV-1a of the learned map and PRNG state at the end
};

/// The engine configuration of the example: defaults (or the few-rewards learner), with the
/// generated scaling ranges.
EngineConfig ExampleEngineConfig(bool few_rewards = false);

/// Raw (unscaled) descriptors of the three takes, in kTakes order, through the engine's own
/// window and scratch (Engine::DescribeUnscaled); the window then holds the last take.
Status TakeDescriptors(GngEngine& engine, Descriptor raw[kTakeCount]);

/// Pretrains engine's GNG with inputs samples of the ideal dataset: a take drawn uniformly,
/// each raw field times (1 + u), u ~ U[-0.05, 0.05], then scaled.
Status PretrainIdeal(GngEngine& engine, const Descriptor raw[kTakeCount], std::uint32_t inputs, Rng& rng);

/// Streams take t into the engine's window (kTakeFrames PushFrame calls), each coordinate
/// plus U[-noise_m, noise_m] when noise_m > 0.
Status FeedTake(GngEngine& engine, std::size_t t, float noise_m, Rng& rng);

/// The whole loop: Init, pretraining, decisions; prints through sink.
LoopResult RunLearningLoop(GngEngine& engine, const LoopConfig& config, const LineSink& sink);

/// FNV-1a over the GNG (alive slots, weights, errors, edge ages), the action table and the
/// engine's PRNG state.
std::uint32_t EngineDigest(const GngEngine& engine);

}  // namespace beckon::example
