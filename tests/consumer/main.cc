// The minimal firmware loop against the packaged core: fill the window, decide, reward.
#include <cmath>
#include <cstdio>

#include "beckon/engine.h"
#include "beckon/teacher.h"

namespace {
beckon::GngEngine engine;
}

int main() {
  beckon::EngineConfig config;
  for (int a = 0; a < 3; ++a) {
    config.descriptor.ranges.coord_min[a] = -1.0F;
    config.descriptor.ranges.coord_max[a] = 3.0F;
  }
  if (!beckon::Ok(engine.Init(config, 1U))) return 1;
  for (int step = 0; step < 6; ++step) {
    for (std::size_t f = 0; f < beckon::kWindowFrames; ++f) {
      const float t = static_cast<float>(f) * 0.1F + static_cast<float>(step);
      if (!beckon::Ok(engine.PushFrame(beckon::Vec3(std::sin(t), std::cos(t), 2.0F)))) return 2;
    }
    beckon::Decision d;
    if (!beckon::Ok(engine.Decide(&d))) return 3;
    const beckon::Reward r = beckon::GoalReward(d, beckon::kTableIGoals[0], config.learner.step_len);
    if (!beckon::Ok(engine.Reward(r))) return 4;
  }
  std::printf("consumer: %zu GNG nodes after 6 decisions\n", engine.model().size());
  return 0;
}
