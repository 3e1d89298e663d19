#pragma once
// Internal: what the model image reads and writes, as one capacity-erased view, and the one
// friend (image::Access) that reaches the private state of Engine, GngModel and KnnModel to
// build it. Only model_image.cc, the public templates of beckon/model_image.h and white-box
// tests use these.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "beckon/engine.h"
#include "beckon/internal/action_view.h"
#include "beckon/internal/gng_view.h"
#include "beckon/models.h"
#include "beckon/status.h"
#include "beckon/teacher.h"

namespace beckon {
namespace image {

/// Capacity-erased view of everything an image reads or writes; built per call, never stored.
/// ModelView writes (Load), ConstModelView (what a const engine gives) only reads (Save); a
/// ModelView converts to a ConstModelView.
template <bool kConst>
struct BasicModelView {
  template <class T>
  using Ptr = std::conditional_t<kConst, const T*, T*>;
  ModelKind kind;
  std::size_t capacity;
  const EngineConfig* config;
  Ptr<Rng> rng;
  BasicActionView<kConst> actions;
  // GNG (null for kNN)
  BasicGngView<kConst> gng;
  Ptr<Nearest> nearest;
  // kNN (null for GNG)
  Ptr<Descriptor> memory;
  Ptr<std::size_t> knn_count;
  // engine
  Ptr<bool> has_pending;
  Ptr<float> rejection;  ///< the engine's rejection threshold (< 0: none)

  template <bool kC = kConst, std::enable_if_t<!kC, int> = 0>
  operator BasicModelView<true>() const {  // implicit by design: writable -> read-only
    return {kind, capacity, config, rng, actions, gng, nearest, memory, knn_count, has_pending, rejection};
  }
};
using ModelView = BasicModelView<false>;
using ConstModelView = BasicModelView<true>;

/// gestures == nullptr: a version 6 image (no vocabulary section, the paper's three implied);
/// otherwise version 7 with gestures[0, count).
Status Save(const ConstModelView& v, const GestureInfo* gestures, std::size_t count, std::uint8_t* buffer,
            std::size_t capacity, std::size_t* size);
/// vocabulary == nullptr: the image's vocabulary is checked and dropped; otherwise it
/// receives it (the paper's three from an image before version 7), kVocabularyFull when it
/// has more gestures than vocabulary->capacity.
Status Load(const ModelView& v, const std::uint8_t* buffer, std::size_t size, const VocabularyView* vocabulary);

/// Reaches the private state of Engine, GngModel and KnnModel (they befriend it). Internal.
struct Access {
  /// The view of an engine: a ModelView of an Engine<Model>, a ConstModelView of a const one.
  template <class E>
  static BasicModelView<std::is_const<E>::value> View(E& e) {
    using Model = std::remove_const_t<decltype(e.model_)>;
    auto& m = e.model_;  // const when e is
    BasicModelView<std::is_const<E>::value> v{};
    v.kind = Model::kKind;
    v.capacity = Model::capacity();
    v.config = &e.config_;
    v.rng = &e.rng_;
    v.actions = m.actions_.view();
    if constexpr (Model::kKind == ModelKind::kGng) {
      v.gng = m.gng_.view();
      v.nearest = &m.nearest_;
    } else {
      v.memory = m.memory_;
      v.knn_count = &m.count_;
    }
    v.has_pending = &e.has_pending_;
    v.rejection = &e.rejection_;
    return v;
  }
};

}  // namespace image
}  // namespace beckon
