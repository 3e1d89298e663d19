#pragma once
// Compile-time capacities of the production engine. The CMake target beckon::core exports
// them as compile definitions (cache variables BECKON_MAX_NODES, BECKON_KNN_CAPACITY), so
// everything that links it agrees; the defaults below are for builds without CMake. Every
// value is checked below. Runtime tunables live in the config structs
// of the module they tune (descriptor.h, gng.h, actions.h).

#include <cstddef>
#include <cstdint>

#ifndef BECKON_MAX_NODES
#define BECKON_MAX_NODES 100  // GNG pool size (paper §III-D: "maximum limit of 100 nodes")
#endif

#ifndef BECKON_KNN_CAPACITY
#define BECKON_KNN_CAPACITY 512  // kNN memory entries (spec §5 memory A holds 300 vectors)
#endif

#ifndef BECKON_WITH_STATISTICS
#define BECKON_WITH_STATISTICS 1  // the statistics descriptor in the engine (core/CMakeLists.txt)
#endif

namespace beckon {

inline constexpr std::size_t kMaxNodes = BECKON_MAX_NODES;
inline constexpr std::size_t kKnnCapacity = BECKON_KNN_CAPACITY;
inline constexpr std::size_t kInstants = 5;                    // dynamic instants per sample
inline constexpr std::size_t kDescriptorDim = kInstants * 4;  // (x, y, z, frame) per instant
inline constexpr std::size_t kWindowFrames = 150;              // 5 s at 30 Hz
inline constexpr float kFrameRateHz = 30.0F;

static_assert(kMaxNodes >= 2 && kMaxNodes <= 1000, "GNG needs 2..1000 nodes (uint16 indices, uint8 triangular ages)");
static_assert(kKnnCapacity >= 1 && kKnnCapacity <= 65535, "kNN memory indices are uint16");
static_assert(kDescriptorDim == 20, "the paper's descriptor is 20-D");
static_assert(kWindowFrames >= 8, "the window must hold the smoothing kernel and peak margins");

}  // namespace beckon
