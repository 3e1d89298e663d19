#pragma once
// The statistics descriptor on the board, platform-neutral like learning_loop.h (the host
// trace program compiles it too, and both must print identical lines):
//
//   the tagged repetitions of the compiled-in recording (live_stream.h) as body frames
//   (StatisticsFrame) -> their raw statistics descriptors through the engine's own body window
//   (PushBody, DescribeUnscaled) -> feature scaling (mean and standard deviation of each
//   feature) -> GNG pretraining on noisy copies -> per step one repetition streamed frame by
//   frame with noise, Decide, goal teacher, Reward -> one text line per decision, a digest.
//
// The recording holds the right hand, the hip centre and the shoulder centre; the joints the
// statistics descriptor reads besides (the left hand, both shoulders) are made from them, the
// left hand mirrored about the body's vertical plane: a synthetic body, for the comparison of
// host and target arithmetic, not for figures.

#include <cstdint>

#include "beckon/engine.h"
#include "learning_loop.h"

namespace beckon::example {

#if BECKON_WITH_STATISTICS
struct StatisticsLoopConfig {
  std::uint64_t engine_seed;
  std::uint64_t stream_seed;      ///< pretraining noise and order, frame noise
  std::uint32_t pretrain_inputs;  ///< GNG pretraining inputs
  std::uint32_t steps;            ///< decisions
  float frame_noise_m;            ///< +- uniform noise on every hand coordinate
  bool few_rewards;               ///< FewRewardsLearner (teach's default) instead of the paper's
};
/// The host/target trace comparison: teach's default learner on the statistics descriptor.
inline constexpr StatisticsLoopConfig kStatisticsTraceConfig = {5U, 6U, 3000U, 2000U, 0.005F, true};

/// Frame i of the recording as the statistics descriptor takes it.
BodyFrame StatisticsFrame(std::size_t i);

LoopResult RunStatisticsLoop(GngEngine& engine, const StatisticsLoopConfig& config, const LineSink& sink);
#endif

}  // namespace beckon::example
