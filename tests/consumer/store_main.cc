// A host program against the packaged core and the packaged host backend (beckon::port_host:
// the hooks and port::DefaultStorage(), an emulated flash): the teaching learner (the
// few-rewards preset) in the firmware loop, then the model saved through beckon::ModelStore
// and loaded into a second engine, which must decide as the first does.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/model_store.h"
#include "beckon/port/port.h"
#include "beckon/teacher.h"

namespace {
beckon::GngEngine taught;
beckon::GngEngine loaded;
std::uint8_t image[beckon::ModelImageCapacity<beckon::GngModel<beckon::kMaxNodes>>()];
std::uint8_t scratch[sizeof image];

void FillWindow(beckon::GngEngine& e, int step) {
  for (std::size_t f = 0; f < beckon::kWindowFrames; ++f) {
    const float t = static_cast<float>(f) * 0.1F + static_cast<float>(step % 3);
    (void)e.PushFrame(beckon::Vec3(std::sin(t), std::cos(t), 2.0F));
  }
}
}  // namespace

int main() {
  beckon::EngineConfig config;
  config.learner = beckon::FewRewardsLearner();
  for (int a = 0; a < 3; ++a) {
    config.descriptor.ranges.coord_min[a] = -1.0F;
    config.descriptor.ranges.coord_max[a] = 3.0F;
  }
  if (!beckon::Ok(taught.Init(config, 1U)) || !beckon::Ok(loaded.Init(config, 2U))) return 1;
  int rewards = 0;
  for (int step = 0; step < 40; ++step) {
    FillWindow(taught, step);
    beckon::Decision d;
    if (!beckon::Ok(taught.Decide(&d))) return 2;
    const beckon::Reward r = beckon::GoalReward(d, beckon::kTableIGoals[0], beckon::DoneTolerance(config.learner));
    if (!beckon::Ok(taught.Reward(r))) return 3;
    ++rewards;
  }
  beckon::ModelStore store;
  if (!beckon::Ok(store.Init(beckon::port::DefaultStorage()))) return 4;
  if (store.LoadEngine(loaded, scratch, sizeof scratch) != beckon::Status::kNoStoredModel) return 5;  // a fresh flash
  if (!beckon::Ok(store.SaveEngine(taught, image, sizeof image))) return 6;
  if (!beckon::Ok(store.LoadEngine(loaded, scratch, sizeof scratch))) return 7;
  // The loaded engine's image is the saved one, byte for byte.
  std::size_t saved_size = 0;
  std::size_t loaded_size = 0;
  static std::uint8_t again[sizeof image];
  if (!beckon::Ok(beckon::SaveModelImage(taught, image, sizeof image, &saved_size))) return 8;
  if (!beckon::Ok(beckon::SaveModelImage(loaded, again, sizeof again, &loaded_size))) return 9;
  if (saved_size != loaded_size || std::memcmp(image, again, saved_size) != 0) return 10;
  // And it decides as the taught one does.
  FillWindow(taught, 0);
  FillWindow(loaded, 0);
  beckon::Decision a;
  beckon::Decision b;
  if (!beckon::Ok(taught.Decide(&a)) || !beckon::Ok(loaded.Decide(&b))) return 11;
  if (a.action.x != b.action.x || a.action.y != b.action.y || a.action.theta != b.action.theta || a.node != b.node) return 12;
  std::printf("consumer_store: %d rewards, %zu GNG nodes, a %zu-byte image saved and loaded through the store\n", rewards,
              loaded.model().size(), saved_size);
  return 0;
}
