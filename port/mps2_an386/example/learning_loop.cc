// The example's learning loop (see learning_loop.h). Compiled for the target and the host;
// everything that reaches the output is integer or IEEE-754 single arithmetic done the same
// way on both (floats are printed from their bits, never through a C library formatter).
#include "learning_loop.h"

#include "text_line.h"

namespace beckon::example {
namespace {

class Fnv1a {
 public:
  void Add(std::uint32_t word) {
    for (int i = 0; i < 4; ++i) {
      hash_ ^= (word >> (8U * static_cast<unsigned>(i))) & 0xFFU;
      hash_ *= 16777619U;
    }
  }
  std::uint32_t value() const { return hash_; }

 private:
  std::uint32_t hash_ = 2166136261U;
};

// One decision on take t: stream it, decide, goal reward, commit. Prints the decision line.
Status Step(GngEngine& engine, const LoopConfig& config, std::uint32_t step, std::size_t t, Rng& rng,
            const LineSink& sink, Reward* reward) {
  BECKON_TRY(FeedTake(engine, t, config.frame_noise_m, rng));
  Decision d;
  BECKON_TRY(engine.Decide(&d));
  const Gesture gesture = kTakes[t].gesture;
  const Reward r = GoalReward(d, kTableIGoals[static_cast<std::size_t>(gesture)], kGoalTolerance);
  BECKON_TRY(engine.Reward(r));
  *reward = r;
  if (config.print_steps) {
    TextLine line;
    line.Text("step=").Unsigned(step).Text(" gesture=").Text(GestureKey(gesture));
    line.Text(" node=").Unsigned(d.node).Text(" branch=").Text(BranchName(d.branch));
    line.Text(" action=(").Fixed3(d.action.x).Text(",").Fixed3(d.action.y).Text(",").Fixed3(d.action.theta);
    line.Text(") reward=").Signed(static_cast<int>(r)).Text(" nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
    line.Text(" bits=").Hex(FloatBits(d.action.x)).Text(",").Hex(FloatBits(d.action.y)).Text(",").Hex(FloatBits(d.action.theta));
    Emit(sink, line);
  }
  return Status::kOk;
}

}  // namespace

EngineConfig ExampleEngineConfig(bool few_rewards) {
  EngineConfig config;
  if (few_rewards) config.learner = FewRewardsLearner();
  for (std::size_t a = 0; a < 3; ++a) {
    config.descriptor.ranges.coord_min[a] = kCoordMin;
    config.descriptor.ranges.coord_max[a] = kCoordMax;
  }
  config.descriptor.ranges.frame_min = kFrameMin;
  config.descriptor.ranges.frame_max = kFrameMax;
  return config;
}

Status TakeDescriptors(GngEngine& engine, Descriptor raw[kTakeCount]) {
  Rng unused(0);  // no noise: FeedTake draws nothing
  for (std::size_t t = 0; t < kTakeCount; ++t) {
    BECKON_TRY(FeedTake(engine, t, 0.0F, unused));
    BECKON_TRY(engine.DescribeUnscaled(&raw[t]));
  }
  return Status::kOk;
}

Status PretrainIdeal(GngEngine& engine, const Descriptor raw[kTakeCount], std::uint32_t inputs, Rng& rng) {
  for (std::uint32_t i = 0; i < inputs; ++i) {
    const Descriptor noisy = NoisyCopy(raw[rng.Below(static_cast<std::uint32_t>(kTakeCount))], 0.05F, rng);
    BECKON_TRY(engine.Pretrain(ScaleDescriptor(noisy, engine.config().descriptor)));
  }
  return Status::kOk;
}

Status FeedTake(GngEngine& engine, std::size_t t, float noise_m, Rng& rng) {
  for (std::size_t f = 0; f < kTakeFrames; ++f) {
    Vec3 p(kTakes[t].xyz[f][0], kTakes[t].xyz[f][1], kTakes[t].xyz[f][2]);
    if (noise_m > 0.0F) {
      for (Eigen::Index a = 0; a < 3; ++a) p[a] += rng.Uniform(-noise_m, noise_m);
    }
    BECKON_TRY(engine.PushFrame(p));
  }
  return Status::kOk;
}

std::uint32_t EngineDigest(const GngEngine& engine) {
  const auto& gng = engine.model().gng();
  const auto& table = engine.model().actions();
  Fnv1a h;
  for (std::size_t i = 0; i < gng.capacity(); ++i) {
    h.Add(gng.alive(i) ? 1U : 0U);
    if (!gng.alive(i)) continue;
    for (Eigen::Index k = 0; k < gng.weight(i).size(); ++k) h.Add(FloatBits(gng.weight(i)[k]));
    h.Add(FloatBits(gng.error(i)));
    h.Add(FloatBits(table.pose(i).x));
    h.Add(FloatBits(table.pose(i).y));
    h.Add(FloatBits(table.pose(i).theta));
    h.Add(static_cast<std::uint32_t>(static_cast<int>(table.reward(i)) + 2));
    for (std::size_t j = i + 1U; j < gng.capacity(); ++j) h.Add(gng.alive(j) ? gng.age(i, j) : 0xFFU);
  }
  h.Add(gng.num_inputs());
  h.Add(static_cast<std::uint32_t>(engine.rng().state()));
  h.Add(static_cast<std::uint32_t>(engine.rng().state() >> 32U));
  return h.value();
}

LoopResult RunLearningLoop(GngEngine& engine, const LoopConfig& config, const LineSink& sink) {
  LoopResult result;
  Rng rng(config.stream_seed);
  Descriptor raw[kTakeCount];
  result.status = engine.Init(ExampleEngineConfig(config.few_rewards), config.engine_seed);
  if (Ok(result.status)) result.status = TakeDescriptors(engine, raw);
  if (Ok(result.status)) result.status = PretrainIdeal(engine, raw, config.pretrain_inputs, rng);
  {
    TextLine line;
    line.Text("pretrained inputs=").Unsigned(config.pretrain_inputs);
    line.Text(" nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
    line.Text(" digest=").Hex(EngineDigest(engine));
    Emit(sink, line);
  }

  std::size_t learned = 0;
  while (Ok(result.status) && result.steps < config.max_steps) {
    const std::uint32_t step = ++result.steps;
    const std::size_t t = (step - 1U) % kTakeCount;
    Reward r = Reward::kUnset;
    result.status = Step(engine, config, step, t, rng, sink, &r);
    if (!Ok(result.status)) break;
    ++result.rewards[static_cast<int>(r) + 1];
    const auto g = static_cast<std::size_t>(kTakes[t].gesture);
    if (r == Reward::kDone && result.learned_step[g] == 0U) {
      result.learned_step[g] = step;
      ++learned;
      TextLine line;
      line.Text("learned gesture=").Text(GestureKey(kTakes[t].gesture)).Text(" step=").Unsigned(step);
      Emit(sink, line);
    }
    if (config.stop_when_learned && learned == kPaperGestures) break;
  }
  result.all_learned = learned == kPaperGestures;

  // Verification round: each gesture once more; a learned mapping answers with reward 0.
  if (Ok(result.status) && config.stop_when_learned && result.all_learned) {
    result.verified = true;
    for (std::size_t t = 0; t < kTakeCount && Ok(result.status); ++t) {
      Reward r = Reward::kUnset;
      result.status = Step(engine, config, result.steps + 1U + static_cast<std::uint32_t>(t), t, rng, sink, &r);
      result.verified = result.verified && Ok(result.status) && r == Reward::kDone;
    }
  }

  result.digest = EngineDigest(engine);
  TextLine line;
  line.Text("summary steps=").Unsigned(result.steps).Text(" learned=").Unsigned(static_cast<std::uint32_t>(learned));
  line.Text("/").Unsigned(static_cast<std::uint32_t>(kPaperGestures));
  for (std::size_t g = 0; g < kPaperGestures; ++g) {
    line.Text(" ").Text(GestureKey(static_cast<Gesture>(g))).Text("@").Unsigned(result.learned_step[g]);
  }
  line.Text(" rewards(-1/0/+1)=").Unsigned(result.rewards[0]).Text("/").Unsigned(result.rewards[1]);
  line.Text("/").Unsigned(result.rewards[2]);
  if (config.stop_when_learned) line.Text(result.verified ? " verified=yes" : " verified=no");
  line.Text(" nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
  line.Text(" digest=").Hex(result.digest).Text(" status=").Text(StatusName(result.status));
  Emit(sink, line);
  return result;
}

}  // namespace beckon::example
