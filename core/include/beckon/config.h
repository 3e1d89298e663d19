#pragma once
// Compile-time capacities of the production engine. The CMake target beckon::core exports
// them as compile definitions (cache variables BECKON_MAX_NODES, BECKON_KNN_CAPACITY,
// BECKON_MAX_GESTURES), so
// everything that links it agrees; the defaults below are for builds without CMake. Every
// value is checked below. Runtime tunables live in the config structs
// of the module they tune (descriptor.h, gng.h, actions.h).

#include <cstddef>
#include <cstdint>

#ifndef BECKON_MAX_NODES
#define BECKON_MAX_NODES 100  // GNG pool size (paper §III-D: "maximum limit of 100 nodes")
#endif

#ifndef BECKON_MAX_GESTURES
#define BECKON_MAX_GESTURES 8  // gestures a vocabulary holds (teacher.h; the paper has 3)
#endif

#ifndef BECKON_KNN_CAPACITY
#define BECKON_KNN_CAPACITY 512  // kNN memory entries (algorithm.md §5 memory A holds 300 vectors)
#endif

// Features beyond the paper, each compiled in with its switch (1) or left out (0), littlefs
// style: the CMake options BECKON_WITH_<FEATURE> (core/CMakeLists.txt) export them with
// beckon::core, so a library and the firmware that links it agree. The host compiles every
// one and chooses at run time with the config; firmware compiles what it uses. A config or a
// model image that needs a feature the build lacks is refused with Status::kUnsupportedFeature
// (beckon/features.h names them). With every switch 0 the engine is the paper's: Q-Kohon on
// the GNG neighbourhood (algorithm.md §3-§4) on the dynamic-instants descriptor (algorithm.md §1).
#ifndef BECKON_WITH_STATISTICS
#define BECKON_WITH_STATISTICS 1  // the statistics descriptor (DescriptorKind::kStatistics)
#endif
#ifndef BECKON_WITH_MONOTONE
#define BECKON_WITH_MONOTONE 1  // the monotone rule (UpdateRule::kMonotone)
#endif
#ifndef BECKON_WITH_STEPS
#define BECKON_WITH_STEPS 1  // step adaptation (step_growth, step_shrink != 1)
#endif
#ifndef BECKON_WITH_ALTERNATE
#define BECKON_WITH_ALTERNATE 1  // the alternating heading search (HeadingSearch::kAlternate)
#endif
#ifndef BECKON_WITH_REGION
#define BECKON_WITH_REGION 1  // the region search (HeadingSearch::kRegion)
#endif
#ifndef BECKON_WITH_SHOWN
#define BECKON_WITH_SHOWN 1  // the refused-end base of the region search (RefusedShown)
#endif
#ifndef BECKON_WITH_WALK
#define BECKON_WITH_WALK 1  // the walk a cluster follows (Decision::follows), on with any spread
#endif
#ifndef BECKON_WITH_ADOPT
#define BECKON_WITH_ADOPT 1  // spread from the GNG cluster (Spread::kNeighbours, kComponent)
#endif
#ifndef BECKON_WITH_TAUGHT
#define BECKON_WITH_TAUGHT 1  // spread of what was taught (Spread::kTaught)
#endif
#ifndef BECKON_WITH_PERONA_MALIK
#define BECKON_WITH_PERONA_MALIK 1  // the Perona-Malik evolution of the paper's descriptor (Evolution::kPeronaMalik)
#endif
#ifndef BECKON_WITH_FOLLOW
#define BECKON_WITH_FOLLOW 1  // the person spotter (SpotMode::kFollow, spotter.h): a spotter setting, in no model image
#endif
#ifndef BECKON_WITH_GROWTH
#define BECKON_WITH_GROWTH 1  // a GNG that grows while a person teaches (GngGrowth::kProtect, kGrow): in no model image
#endif
#ifndef BECKON_WITH_NEAREST
#define BECKON_WITH_NEAREST (BECKON_WITH_STATISTICS && BECKON_WITH_TAUGHT)  // Spread::kNearest
#endif

#ifndef BECKON_WITH_SHARE
#define BECKON_WITH_SHARE BECKON_WITH_NEAREST  // Spread::kShared
#endif

namespace beckon {

inline constexpr std::size_t kMaxNodes = BECKON_MAX_NODES;
inline constexpr std::size_t kKnnCapacity = BECKON_KNN_CAPACITY;
inline constexpr std::size_t kMaxGestures = BECKON_MAX_GESTURES;
inline constexpr std::size_t kInstants = 5;                    // dynamic instants per sample
inline constexpr std::size_t kDescriptorDim = kInstants * 4;  // (x, y, z, frame) per instant
inline constexpr std::size_t kWindowFrames = 150;              // 5 s at 30 Hz
inline constexpr float kFrameRateHz = 30.0F;

static_assert(kMaxNodes >= 2 && kMaxNodes <= 1000, "GNG needs 2..1000 nodes (uint16 indices, uint8 triangular ages)");
static_assert(kMaxGestures >= 3 && kMaxGestures <= 255, "a vocabulary holds the paper's 3 gestures, at most 255 (u8 indices)");
static_assert(kKnnCapacity >= 1 && kKnnCapacity <= 65535, "kNN memory indices are uint16");
static_assert(kDescriptorDim == 20, "the paper's descriptor is 20-D");
// What a feature builds on.
static_assert(!BECKON_WITH_SHOWN || BECKON_WITH_REGION, "the refused-end base (BECKON_WITH_SHOWN) is the region search's");
static_assert(!(BECKON_WITH_ADOPT || BECKON_WITH_TAUGHT) || BECKON_WITH_WALK,
              "every spread continues its cluster's walk: BECKON_WITH_ADOPT and BECKON_WITH_TAUGHT need BECKON_WITH_WALK");
static_assert(!BECKON_WITH_NEAREST || (BECKON_WITH_TAUGHT && BECKON_WITH_STATISTICS),
              "Spread::kNearest adopts as kTaught does, in the statistics descriptor's space: it needs both");
static_assert(!BECKON_WITH_SHARE || BECKON_WITH_NEAREST,
              "Spread::kShared follows the walk of the nodes nearest to the input as kNearest does: it needs it");
static_assert(kWindowFrames >= 8, "the window must hold the smoothing kernel and peak margins");

}  // namespace beckon
