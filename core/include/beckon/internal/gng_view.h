#pragma once
// Internal: the capacity-erased storage view of a Gng and the algorithms compiled once over it
// (gng.cc). Only the core's own sources and white-box tests use these; the public API is the
// Gng class (beckon/gng.h), which includes this header for its layout.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "beckon/config.h"
#include "beckon/types.h"

namespace beckon {

struct GngConfig;
struct Nearest;
struct GngStepResult;

inline constexpr std::uint8_t kNoEdge = 0xFF;

/// Number of bytes of the triangular age matrix of a capacity.
constexpr std::size_t EdgeSlots(std::size_t capacity) { return capacity * (capacity - 1U) / 2U; }

/// Nodes per vector operation of the nearest-node search. x86-64 hosts compute 16 nodes at
/// once (gng.cc picks AVX-512, AVX2 or SSE2 at run time); elsewhere one node at a time.
#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
inline constexpr std::size_t kNodeLanes = 16;
#else
inline constexpr std::size_t kNodeLanes = 1;
#endif

/// Slots rounded up to whole blocks of kNodeLanes (the padding slots are never alive).
constexpr std::size_t NodeStride(std::size_t capacity) { return (capacity + kNodeLanes - 1U) / kNodeLanes * kNodeLanes; }

/// 32-bit words per row of the adjacency bit matrix.
constexpr std::size_t AdjacencyWords(std::size_t capacity) { return (capacity + 31U) / 32U; }

/// How a node's edges are listed besides the ages. The node-parallel kernels (kNodeLanes > 1)
/// move the winner's neighbours by its row of an adjacency bit matrix kept equal to the ages.
/// One node at a time (Cortex-M), the neighbours are read from the ages themselves, in the
/// same ascending order, and each node keeps only its number of edges: 2 bytes a node instead
/// of a 16-byte row at 100 nodes (1,400 B less RAM). Same decisions either way (the trace
/// tests compare the host's bits with the target's counts).
inline constexpr bool kAdjacencyBits = kNodeLanes > 1;
using LinkWord = std::conditional_t<kAdjacencyBits, std::uint32_t, std::uint16_t>;
/// LinkWords per node: its adjacency row, or its edge count.
constexpr std::size_t LinkWords(std::size_t capacity) { return kAdjacencyBits ? AdjacencyWords(capacity) : 1U; }

/// Capacity-erased view of a Gng's storage, built per call; never stored. GngView writes,
/// ConstGngView (what a const Gng gives) only reads; a GngView converts to a ConstGngView.
template <bool kConst>
struct BasicGngView {
  template <class T>
  using Ptr = std::conditional_t<kConst, const T*, T*>;
  Ptr<float> weight;              ///< blocks of kNodeLanes nodes, component-major inside: see Column
  Ptr<float> error;               ///< capacity entries; 0 in free slots
  Ptr<std::uint8_t> alive;        ///< stride entries; the padding lanes stay 0
  Ptr<std::uint8_t> age;          ///< EdgeSlots(capacity) bytes, EdgeIndex order, kNoEdge = no edge
  /// capacity rows of LinkWords(capacity): with kAdjacencyBits bit j of row i = edge (i, j),
  /// else the number of edges at node i.
  Ptr<LinkWord> links;
  std::size_t capacity;
  std::size_t stride;             ///< NodeStride(capacity)
  Ptr<std::uint16_t> count;
  Ptr<std::uint32_t> num_inputs;
  /// 1 when an alive node may be isolated: an edge died (or the edges were loaded) since the
  /// last one-per-step scan that found none. A cache: not in the model image.
  Ptr<std::uint8_t> isolation_pending;
  const GngConfig* config;

  template <bool kC = kConst, std::enable_if_t<!kC, int> = 0>
  operator BasicGngView<true>() const {  // implicit by design: writable -> read-only
    return {weight, error, alive, age, links, capacity, stride, count, num_inputs, isolation_pending, config};
  }
};
using GngView = BasicGngView<false>;
using ConstGngView = BasicGngView<true>;

namespace gng {
/// Component 0 of node i's weight; component k is k * kNodeLanes floats further. Within a
/// block of kNodeLanes nodes the weights are stored component by component, so one vector
/// load takes one component of kNodeLanes nodes; with one lane this is plain node-by-node.
inline std::size_t ColumnOffset(std::size_t i) { return (i / kNodeLanes) * kNodeLanes * kDescriptorDim + i % kNodeLanes; }
inline float* Column(const GngView& v, std::size_t i) { return v.weight + ColumnOffset(i); }
inline const float* Column(const ConstGngView& v, std::size_t i) { return v.weight + ColumnOffset(i); }

/// Calls f(j) for every neighbour j of node i, ascending j. O(degree + capacity / 32) with
/// kAdjacencyBits, else O(capacity) (i's ages: row i of the triangle, then column i).
/// f may remove the edge (i, j) it is given, and no other.
template <class F>
void ForEachNeighbour(const ConstGngView& v, std::size_t i, F&& f) {
  if constexpr (kAdjacencyBits) {
    const std::size_t words = AdjacencyWords(v.capacity);
    const LinkWord* row = v.links + i * words;
    for (std::size_t w = 0; w < words; ++w) {
      for (std::uint32_t bits = row[w]; bits != 0U; bits &= bits - 1U) {
        f(static_cast<NodeIndex>(w * 32U + static_cast<std::size_t>(__builtin_ctz(bits))));
      }
    }
  } else {
    std::size_t left = v.links[i];  // the walk ends at i's last edge
    const std::uint8_t* lower = v.age + i * (i - 1U) / 2U;  // (j, i) for j < i: EdgeIndex order
    for (std::size_t j = 0; j < i && left != 0U; ++j) {
      if (lower[j] != kNoEdge) {
        --left;
        f(static_cast<NodeIndex>(j));
      }
    }
    std::size_t k = (i + 1U) * i / 2U + i;  // EdgeIndex(i, i + 1), then + j for (i, j + 1)
    for (std::size_t j = i + 1U; j < v.capacity && left != 0U; k += j, ++j) {
      if (v.age[k] != kNoEdge) {
        --left;
        f(static_cast<NodeIndex>(j));
      }
    }
  }
}

void Clear(const GngView& v);
NodeIndex Seed(const GngView& v, const Descriptor& w);
/// `scratch`: NodeStride(capacity) floats when kNodeLanes > 1 (unused otherwise).
Nearest FindNearest(const ConstGngView& v, const Descriptor& xi, float* scratch);
/// One node at a time with the exact early exit (distance.h): the Cortex-M search, and the
/// reference the node-parallel kernels are tested against. Same result as FindNearest.
Nearest FindNearestScalar(const ConstGngView& v, const Descriptor& xi);
/// `frozen`: null, or AdjacencyWords(capacity) words whose set bits name nodes never moved nor
/// removed by this step.
GngStepResult Step(const GngView& v, const Descriptor& xi, const Nearest& nearest, const std::uint32_t* frozen = nullptr);
NodeIndex InsertAt(const GngView& v, const Descriptor& w, NodeIndex link);
bool RemoveNode(const GngView& v, std::size_t i);
std::size_t EdgeIndex(std::size_t a, std::size_t b);
Descriptor Weight(const ConstGngView& v, std::size_t i);
void SetWeight(const GngView& v, std::size_t i, const Descriptor& w);
/// Rebuilds the adjacency bits (or edge counts) from the ages (after the ages were written directly).
void RebuildAdjacency(const GngView& v);
}  // namespace gng

}  // namespace beckon
