#pragma once
// Internal: what the model image reads and writes, as one capacity-erased view, and the one
// friend (image::Access) that reaches the private state of Engine, GngModel and KnnModel to
// build it. Only model_image.cc, the public templates of beckon/model_image.h and white-box
// tests use these.

#include <cstddef>
#include <cstdint>

#include "beckon/engine.h"
#include "beckon/internal/action_view.h"
#include "beckon/internal/gng_view.h"
#include "beckon/models.h"
#include "beckon/status.h"

namespace beckon {
namespace image {

/// Capacity-erased view of everything an image reads or writes; built per call, never stored.
struct ModelView {
  ModelKind kind;
  std::size_t capacity;
  const EngineConfig* config;
  Rng* rng;
  Pose* pose;
  Reward* reward;
  float* step;
  std::uint8_t* search;
  std::uint32_t* stamp;
  std::uint16_t* tried;
  std::uint32_t* clock;
  // GNG (null for kNN)
  GngView gng;
  Nearest* nearest;
  // kNN (null for GNG)
  Descriptor* memory;
  std::size_t* knn_count;
  // engine
  bool* has_pending;
  float* rejection;  ///< the engine's rejection threshold (< 0: none)
};

Status Save(const ModelView& v, std::uint8_t* buffer, std::size_t capacity, std::size_t* size);
Status Load(const ModelView& v, const std::uint8_t* buffer, std::size_t size);

/// Reaches the private state of Engine, GngModel and KnnModel (they befriend it). Internal.
struct Access {
  static void SetActions(const ActionView& a, ModelView* v) {
    v->pose = a.pose;
    v->reward = a.reward;
    v->step = a.step;
    v->search = a.search;
    v->stamp = a.stamp;
    v->tried = a.tried;
    v->clock = a.clock;
  }
  template <std::size_t kCap>
  static ModelView View(Engine<GngModel<kCap>>& e) {
    GngModel<kCap>& m = e.model_;
    ModelView v{};
    v.kind = ModelKind::kGng;
    v.capacity = kCap;
    v.config = &e.config_;
    v.rng = &e.rng_;
    SetActions(m.actions_.view(), &v);
    v.gng = m.gng_.view();
    v.nearest = &m.nearest_;
    v.has_pending = &e.has_pending_;
    v.rejection = &e.rejection_;
    return v;
  }
  template <std::size_t kCap>
  static ModelView View(Engine<KnnModel<kCap>>& e) {
    KnnModel<kCap>& m = e.model_;
    ModelView v{};
    v.kind = ModelKind::kKnn;
    v.capacity = kCap;
    v.config = &e.config_;
    v.rng = &e.rng_;
    SetActions(m.actions_.view(), &v);
    v.memory = m.memory_;
    v.knn_count = &m.count_;
    v.has_pending = &e.has_pending_;
    v.rejection = &e.rejection_;
    return v;
  }
};

}  // namespace image
}  // namespace beckon
