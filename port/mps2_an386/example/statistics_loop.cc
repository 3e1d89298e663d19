// The statistics descriptor's learning loop (see statistics_loop.h). Compiled for the target
// and the host; what reaches the output is integer or IEEE-754 single arithmetic done the same
// way on both (floats are printed from their bits).
#include "statistics_loop.h"

#include <cmath>

#include "live_loop.h"
#include "live_stream.h"
#include "text_line.h"

#if BECKON_WITH_STATISTICS
namespace beckon::example {
namespace {

// Tag k's window into the engine's body window, each hand coordinate plus U[-noise_m, noise_m].
Status FeedWindow(GngEngine& engine, std::size_t k, float noise_m, Rng& rng) {
  const std::size_t start = TagWindowStart(k);
  for (std::size_t i = 0; i < kWindowFrames; ++i) {
    BodyFrame f = StatisticsFrame(start + i);
    if (noise_m > 0.0F) {
      for (Eigen::Index a = 0; a < 3; ++a) {
        f.hand_right[a] += rng.Uniform(-noise_m, noise_m);
        f.hand_left[a] += rng.Uniform(-noise_m, noise_m);
      }
    }
    BECKON_TRY(engine.PushBody(f));
  }
  return Status::kOk;
}

Descriptor g_raw[kLiveTagCount];  // the tag windows' raw descriptors (static: the target's stack is small)

}  // namespace

BodyFrame StatisticsFrame(std::size_t i) {
  const float* f = kLiveStream[i];
  BodyFrame b;
  b.hand_right = Vec3(f[0], f[1], f[2]);
  b.hip_centre = Vec3(f[3], f[4], f[5]);
  b.shoulder_centre = Vec3(f[6], f[7], f[8]);
  b.hand_left = Vec3(2.0F * f[3] - f[0], f[1], f[2]);
  b.shoulder_left = b.shoulder_centre + Vec3(-0.17F, -0.02F, 0.0F);
  b.shoulder_right = b.shoulder_centre + Vec3(0.17F, -0.02F, 0.0F);
  return b;
}

LoopResult RunStatisticsLoop(GngEngine& engine, const StatisticsLoopConfig& config, const LineSink& sink) {
  LoopResult result;
  Rng rng(config.stream_seed);
  EngineConfig ec;
  if (config.few_rewards) ec.learner = FewRewardsLearner();
  ec.descriptor.kind = DescriptorKind::kStatistics;
  for (std::size_t j = 0; j < kDescriptorDim; ++j) ec.descriptor.features.scale[j] = 1.0F;  // until fitted
  result.status = engine.Init(ec, config.engine_seed);
  for (std::size_t k = 0; k < kLiveTagCount && Ok(result.status); ++k) {
    result.status = FeedWindow(engine, k, 0.0F, rng);
    if (Ok(result.status)) result.status = engine.DescribeUnscaled(&g_raw[k]);
  }
  // Feature scaling: each feature's mean and population standard deviation over the windows.
  for (std::size_t j = 0; j < kDescriptorDim && Ok(result.status); ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    float sum = 0.0F;
    for (std::size_t k = 0; k < kLiveTagCount; ++k) sum += g_raw[k][e];
    const float mean = sum / static_cast<float>(kLiveTagCount);
    float squares = 0.0F;
    for (std::size_t k = 0; k < kLiveTagCount; ++k) squares += (g_raw[k][e] - mean) * (g_raw[k][e] - mean);
    const float sd = std::sqrt(squares / static_cast<float>(kLiveTagCount));
    ec.descriptor.features.offset[j] = mean;
    ec.descriptor.features.scale[j] = sd > 1e-6F ? sd : 1.0F;
  }
  if (Ok(result.status)) result.status = engine.Init(ec, config.engine_seed);
  for (std::uint32_t i = 0; i < config.pretrain_inputs && Ok(result.status); ++i) {
    const std::size_t k = rng.Below(static_cast<std::uint32_t>(kLiveTagCount));
    result.status = engine.Pretrain(ScaleDescriptor(NoisyCopy(g_raw[k], 0.05F, rng), ec.descriptor));
  }
  {
    TextLine line;
    line.Text("statistics pretrained inputs=").Unsigned(config.pretrain_inputs);
    line.Text(" nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
    line.Text(" digest=").Hex(EngineDigest(engine)).Text(" status=").Text(StatusName(result.status));
    Emit(sink, line);
  }
  const float tolerance = DoneTolerance(ec.learner);
  while (Ok(result.status) && result.steps < config.steps) {
    const std::uint32_t step = ++result.steps;
    const std::size_t k = (step - 1U) % kLiveTagCount;
    const Gesture gesture = kLiveTags[k].gesture;
    result.status = FeedWindow(engine, k, config.frame_noise_m, rng);
    Decision d;
    if (Ok(result.status)) result.status = engine.Decide(&d);
    if (!Ok(result.status)) break;
    const Reward r = GoalReward(d, kTableIGoals[static_cast<std::size_t>(gesture)], tolerance);
    result.status = engine.Reward(r);
    ++result.rewards[static_cast<int>(r) + 1];
    TextLine line;
    line.Text("statistics step=").Unsigned(step).Text(" gesture=").Text(GestureKey(gesture));
    line.Text(" node=").Unsigned(d.node).Text(" branch=").Text(BranchName(d.branch));
    line.Text(" reward=").Signed(static_cast<int>(r)).Text(" nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
    line.Text(" bits=").Hex(FloatBits(d.action.x)).Text(",").Hex(FloatBits(d.action.y)).Text(",").Hex(FloatBits(d.action.theta));
    Emit(sink, line);
  }
  result.digest = EngineDigest(engine);
  TextLine line;
  line.Text("statistics summary steps=").Unsigned(result.steps);
  line.Text(" rewards(-1/0/+1)=").Unsigned(result.rewards[0]).Text("/").Unsigned(result.rewards[1]);
  line.Text("/").Unsigned(result.rewards[2]);
  line.Text(" nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
  line.Text(" digest=").Hex(result.digest).Text(" status=").Text(StatusName(result.status));
  Emit(sink, line);
  return result;
}

}  // namespace beckon::example
#endif  // BECKON_WITH_STATISTICS
