#pragma once
// Spec §2: Growing Neural Gas (Fritzke 1995, DemoGNG step order) over a static pool.
//
// Gng<kCapacity> holds everything by value: node weights (node-parallel: one row per
// component), errors, an alive flag per slot, the edge ages as a strict triangular byte
// matrix (capacity*(capacity-1)/2 bytes; 0xFF = no edge), so edges are symmetric by
// construction and edge storage can never overflow, and beside them either an adjacency bit
// matrix kept equal to "age != 0xFF" that lists a node's neighbours in O(degree) (the host's
// node-parallel kernels need it) or, one node at a time (Cortex-M), each node's edge count.
// Node slots are stable: a removed node frees its slot, an inserted node takes the lowest free
// slot. The logic is compiled once (gng.cc) over a capacity-erased view.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/internal/gng_view.h"
#include "beckon/status.h"
#include "beckon/types.h"

namespace beckon {

/// Error decay (algorithm.md §2 step 8; residual risk 4).
enum class ErrorDecay : std::uint8_t {
  kEveryStep,       ///< default: Fritzke step 10, DemoGNG forgetFactor
  kInsertionSteps,  ///< option: the paper's listing (decay inside the insertion `if`)
};

/// What the GNG does while a person teaches (beyond the paper; GngModel, models.h). The
/// network keeps learning from every rewarded performance either way; the options keep what was
/// taught where it was taught, so that a gesture added later cannot drag or remove it.
enum class GngGrowth : std::uint8_t {
  kNone,     ///< default: the paper's GNG, one full step per reward, trained nodes as any other
  kProtect,  ///< option: trained nodes are never moved (as winner or neighbour) nor removed
  /// option: kProtect, and a rewarded performance farther from its nearest node s1 than every
  /// edge of s1 is long gets a node of its own at the performance (linked to s1; the pool full,
  /// the untrained node of least error other than s1 makes room): the new node takes s1's
  /// learner state and the reward, s1 keeps its own.
  kGrow,
};

/// Which nodes left without edges are removed (algorithm.md §2 step 6).
enum class IsolatedRemoval : std::uint8_t {
  kAll,         ///< option: Fritzke / paper Algorithm 1 line 12, all of them
  kOnePerStep,  ///< default (algorithm.md §2 step 6): DemoGNG, at most one per step, only while more than 2 nodes
};

struct GngConfig {
  float eps_b = 0.05F;     ///< winner learning rate, (0, 1]
  float eps_n = 0.0006F;   ///< neighbour learning rate, [0, 1]
  std::uint32_t lambda = 100;  ///< insert a node every lambda inputs, >= 1
  float alpha = 0.5F;      ///< error decrease of q and f on insertion, [0, 1]
  float beta = 0.0005F;    ///< error decay per step, [0, 1)
  std::uint8_t max_age = 88;   ///< edges older than this are removed, 1..253
  ErrorDecay decay = ErrorDecay::kEveryStep;
  IsolatedRemoval removal = IsolatedRemoval::kOnePerStep;
  /// Beyond the paper, teaching only (GngModel::Commit); not in the model image yet.
  GngGrowth growth = GngGrowth::kNone;

  Status Validate() const;
};
static_assert(sizeof(GngConfig) == 24, "GngConfig has no implicit padding");

/// The nearest and second-nearest alive nodes of an input (kNoNode when absent).
struct Nearest {
  NodeIndex s1 = kNoNode;
  NodeIndex s2 = kNoNode;
  float d1_sq = 0.0F;
  float d2_sq = 0.0F;
};

/// What one step changed in the node set.
struct GngStepResult {
  NodeIndex inserted = kNoNode;   ///< slot of the node inserted this step
  std::uint16_t removed = 0;      ///< number of isolated nodes removed this step
};

namespace gng {
/// Nodes per vector operation of FindNearest on this CPU: 16 (AVX-512), 8 (AVX2), 4 (SSE2),
/// 1 (no vector kernel).
std::size_t NearestLanes();
}  // namespace gng

template <std::size_t kCapacity>
class Gng {
  static_assert(kCapacity >= 2, "a GNG needs at least two nodes");
  static_assert(kCapacity < kNoNode, "node indices are 16 bits");
  static constexpr std::size_t kStride = NodeStride(kCapacity);
  static constexpr std::size_t kWords = LinkWords(kCapacity);

 public:
  static constexpr std::size_t capacity() { return kCapacity; }

  /// Validates config and empties the network. On error nothing changes.
  Status Init(const GngConfig& config) {
    BECKON_TRY(config.Validate());
    config_ = config;
    gng::Clear(view());
    return Status::kOk;
  }

  /// While fewer than two nodes exist, adds w as a node unless it equals an existing one
  /// (Fritzke: the two initial nodes are drawn from P(xi)). Returns the new slot or kNoNode.
  /// Seeding is not an input: num_inputs() does not change.
  NodeIndex Seed(const Descriptor& w) { return gng::Seed(view(), w); }

  /// s1 and s2 of xi. O(capacity * dim).
  Nearest FindNearest(const Descriptor& xi) const {
    float scratch[kNodeLanes > 1 ? kStride : 1];
    return gng::FindNearest(view(), xi, scratch);
  }

  /// One adaptation step (algorithm.md §2 steps 2-8) with s1 and s2 from FindNearest(xi) on the
  /// unchanged network. Precondition: size() >= 2 and nearest.s2 != kNoNode.
  GngStepResult Step(const Descriptor& xi, const Nearest& nearest) { return gng::Step(view(), xi, nearest); }
  /// Step with the nodes whose bit is set in `frozen` (AdjacencyWords(capacity) words) never
  /// moved nor removed (GngGrowth::kProtect). A null `frozen` is Step.
  GngStepResult Step(const Descriptor& xi, const Nearest& nearest, const std::uint32_t* frozen) {
    return gng::Step(view(), xi, nearest, frozen);
  }

  /// Adds a node at w in the lowest free slot, error 0, linked to `link` (age 0) when that is
  /// alive. Returns the slot, or kNoNode when the pool is full. Not an input.
  NodeIndex InsertAt(const Descriptor& w, NodeIndex link) { return gng::InsertAt(view(), w, link); }
  /// Removes alive node i and its edges (its slot is free again); false when i is not alive.
  bool RemoveNode(std::size_t i) { return gng::RemoveNode(view(), i); }

  std::size_t size() const { return count_; }
  std::uint32_t num_inputs() const { return num_inputs_; }
  const GngConfig& config() const { return config_; }
  bool alive(std::size_t i) const { return i < kCapacity && alive_[i] != 0U; }
  Descriptor weight(std::size_t i) const { return gng::Weight(view(), i); }
  float error(std::size_t i) const { return error_[i]; }
  /// Age of edge (a, b), or kNoEdge. a != b.
  std::uint8_t age(std::size_t a, std::size_t b) const { return age_[gng::EdgeIndex(a, b)]; }
  bool connected(std::size_t a, std::size_t b) const { return a != b && age(a, b) != kNoEdge; }
  /// The adjacency bit of (a, b), kept equal to connected(a, b) (tests check it); without
  /// the bits (kAdjacencyBits false) connected(a, b) itself.
  bool adjacent(std::size_t a, std::size_t b) const {
    if constexpr (kAdjacencyBits) {
      return ((links_[a * kWords + b / 32U] >> (b % 32U)) & 1U) != 0U;
    } else {
      return connected(a, b);
    }
  }
  /// The number of edges at node i: kept equal to the ages' (tests check it). O(capacity / 32)
  /// with the adjacency bits, O(1) with the edge counts (gng_view.h: kAdjacencyBits).
  std::size_t degree(std::size_t i) const {
    if constexpr (kAdjacencyBits) {
      std::size_t n = 0;
      for (std::size_t w = 0; w < kWords; ++w) n += static_cast<std::size_t>(__builtin_popcount(links_[i * kWords + w]));
      return n;
    } else {
      return links_[i];
    }
  }

  /// Calls f(j) for every neighbour j of node i, in ascending slot order.
  template <class F>
  void ForEachNeighbour(std::size_t i, F&& f) const {
    gng::ForEachNeighbour(view(), i, f);
  }

  /// The capacity-erased view the core algorithms work on (gng.cc, models.h).
  GngView view() {
    return {weight_, error_, alive_, age_, links_, kCapacity, kStride, &count_, &num_inputs_, &isolation_pending_, &config_};
  }
  ConstGngView view() const {
    return {weight_, error_, alive_, age_, links_, kCapacity, kStride, &count_, &num_inputs_, &isolation_pending_, &config_};
  }

  std::size_t edge_count() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < EdgeSlots(kCapacity); ++k) n += (age_[k] != kNoEdge) ? 1U : 0U;
    return n;
  }

 private:
  GngConfig config_{};
  // Node-parallel blocks (gng::Column): one vector load takes one component of 16 nodes.
  alignas(kNodeLanes * sizeof(float)) float weight_[kDescriptorDim * kStride] = {};
  float error_[kCapacity] = {};
  std::uint8_t alive_[kStride] = {};
  std::uint8_t age_[EdgeSlots(kCapacity)] = {};
  LinkWord links_[kCapacity * kWords] = {};  // adjacency rows, or edge counts (gng_view.h)
  std::uint32_t num_inputs_ = 0;
  std::uint16_t count_ = 0;
  std::uint8_t isolation_pending_ = 1;  ///< see GngView::isolation_pending
};

}  // namespace beckon
